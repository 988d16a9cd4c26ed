#pragma once
// The model's step written once more, plainly, on the host (docs/model.md sections 2-5): Eq. (1)
// by brute force over every pair and wall, and velocity Verlet in the vial frame with the
// closing kick's Coriolis term solved by a 3x3 linear solve. It shares no code with the
// kernels but the pair laws' constants and the wall geometry's definition, so it is the
// independent check of the pinned references (tests/pinned_reference_test.cpp).
#include <Eigen/Dense>
#include <cmath>
#include <vector>

#include "kernels/contact_law.hpp"
#include "kernels/frame_terms.hpp"
#include "kernels/vial_geometry.hpp"

namespace millfire::test {

struct HostBody {
  Eigen::Vector3d r = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero(), f = Eigen::Vector3d::Zero();
  double radius = 0, mass = 0;
};

struct HostEnergy {
  double kinetic = 0, gravitational = 0, elastic = 0;
};

// G - A - dW x r - 2 W x v - W x (W x r), vial-frame components.
inline Eigen::Vector3d frame_acceleration(const FrameTerms& f, const Eigen::Vector3d& r, const Eigen::Vector3d& v) {
  auto vec = [](const Vec3& a) { return Eigen::Vector3d(a.x, a.y, a.z); };
  const Eigen::Vector3d w = vec(f.angular_velocity);
  return vec(f.gravity) - vec(f.origin_acceleration) - vec(f.angular_acceleration).cross(r) - 2 * w.cross(v) -
         w.cross(w.cross(r));
}

// Calls visit(type, m*, overlap, overlap rate, normal on the first body, first, second or
// null for a wall) for every contact with overlap > 0, by brute force over every pair and
// wall.
template <class Visit>
void visit_contacts(std::vector<HostBody>& powder, std::vector<HostBody>& balls, const VialGeometry& vial,
                    Visit&& visit) {
  auto walls = [&](PairType type, HostBody& b) {
    const double rho = std::hypot(b.r.y(), b.r.z());
    const double side = b.radius - (vial.radius - rho);
    if (side > 0 && rho > 0) {
      const Eigen::Vector3d n(0, -b.r.y() / rho, -b.r.z() / rho);
      visit(type, b.mass, side, -b.v.dot(n), n, &b, nullptr);
    }
    const double base = b.radius - (vial.half_length - std::fabs(b.r.x()));
    if (base > 0) {
      const Eigen::Vector3d n(b.r.x() > 0 ? -1.0 : 1.0, 0, 0);
      visit(type, b.mass, base, -b.v.dot(n), n, &b, nullptr);
    }
  };
  auto pair = [&](PairType type, HostBody& a, HostBody& b) {
    // Apart by more than the reach along one axis, with a margin far beyond rounding: no
    // contact (the test below decides every other pair, as without this one).
    const double reach = (a.radius + b.radius) * (1 + 1e-9);
    if (std::fabs(a.r.x() - b.r.x()) > reach || std::fabs(a.r.y() - b.r.y()) > reach ||
        std::fabs(a.r.z() - b.r.z()) > reach)
      return;
    const Eigen::Vector3d d = a.r - b.r;
    const double dist = d.norm();
    const double overlap = a.radius + b.radius - dist;
    if (overlap <= 0) return;
    const Eigen::Vector3d n = d / dist;
    visit(type, a.mass * b.mass / (a.mass + b.mass), overlap, -(a.v - b.v).dot(n), n, &a, &b);
  };
  for (size_t i = 0; i < powder.size(); ++i) {
    walls(PairType::particle_vial, powder[i]);
    for (size_t j = i + 1; j < powder.size(); ++j) pair(PairType::particle_particle, powder[i], powder[j]);
    for (HostBody& ball : balls) pair(PairType::ball_particle, powder[i], ball);
  }
  for (size_t i = 0; i < balls.size(); ++i) {
    walls(PairType::ball_vial, balls[i]);
    for (size_t j = i + 1; j < balls.size(); ++j) pair(PairType::ball_ball, balls[i], balls[j]);
  }
}

class HostReferenceStep {
 public:
  HostReferenceStep(std::vector<HostBody> powder, std::vector<HostBody> balls, VialGeometry vial, ContactLaws laws)
      : powder_(std::move(powder)), balls_(std::move(balls)), vial_(vial), laws_(laws) {
    forces();
  }

  const std::vector<HostBody>& powder() const { return powder_; }
  const std::vector<HostBody>& balls() const { return balls_; }

  // One step from frame `now` (at t) to frame `next` (at t + dt).
  void step(const FrameTerms& now, const FrameTerms& next, double dt) {
    for (auto* set : {&powder_, &balls_})
      for (HostBody& b : *set) {
        b.v += 0.5 * dt * (b.f / b.mass + frame_acceleration(now, b.r, b.v));
        b.r += dt * b.v;
      }
    forces();  // the dashpot sees the half-step velocity, as in the model's step
    const Eigen::Vector3d w = vec(next.angular_velocity);
    Eigen::Matrix3d coriolis;  // (I + dt [W]x) v(t+dt) = b
    coriolis << 1, -dt * w.z(), dt * w.y(), dt * w.z(), 1, -dt * w.x(), -dt * w.y(), dt * w.x(), 1;
    for (auto* set : {&powder_, &balls_})
      for (HostBody& b : *set) {
        const Eigen::Vector3d without_coriolis =
            frame_acceleration(next, b.r, Eigen::Vector3d::Zero());  // G - A - dW x r - W x (W x r)
        const Eigen::Vector3d rhs = b.v + 0.5 * dt * (b.f / b.mass + without_coriolis);
        b.v = coriolis.partialPivLu().solve(rhs);
      }
  }

  HostEnergy energy(const Vec3& gravity) const {
    HostEnergy e;
    const Eigen::Vector3d g = vec(gravity);
    for (const auto* set : {&powder_, &balls_})
      for (const HostBody& b : *set) {
        e.kinetic += 0.5 * b.mass * b.v.squaredNorm();
        e.gravitational -= b.mass * g.dot(b.r);
      }
    auto powder = powder_;
    auto balls = balls_;
    visit_contacts(powder, balls, vial_,
                   [&](PairType type, double m_star, double overlap, double, const Eigen::Vector3d&, HostBody*,
                       HostBody*) { e.elastic += 0.5 * laws_[type].k_n(m_star) * overlap * overlap; });
    return e;
  }

 private:
  static Eigen::Vector3d vec(const Vec3& v) { return {v.x, v.y, v.z}; }
  // The reference cases use the linear law of Eq. (1), which needs no R*.
  static double linear_only() { return 0.0; }

  void forces() {
    for (auto* set : {&powder_, &balls_})
      for (HostBody& b : *set) b.f.setZero();
    visit_contacts(powder_, balls_, vial_,
                   [&](PairType type, double m_star, double overlap, double rate, const Eigen::Vector3d& n, HostBody* a,
                       HostBody* b) {
                     const Eigen::Vector3d f = laws_.normal_force(type, m_star, overlap, rate, linear_only) * n;
                     a->f += f;
                     if (b) b->f -= f;
                   });
  }

  std::vector<HostBody> powder_, balls_;
  VialGeometry vial_;
  ContactLaws laws_;
};

}  // namespace millfire::test
