// The per-step folding of the frame's accelerations into the kicks' affine maps
// (kernels/verlet.hpp).
#include "verlet.hpp"

namespace millfire {
namespace {

// [a]x: the matrix with [a]x r = a x r.
Mat3 cross_matrix(Vec3 a) { return {{0, -a.z, a.y}, {a.z, 0, -a.x}, {-a.y, a.x, 0}}; }

Mat3 scaled(double s, const Mat3& m) { return {s * m.row0, s * m.row1, s * m.row2}; }
Mat3 sum(const Mat3& a, const Mat3& b) { return {a.row0 + b.row0, a.row1 + b.row1, a.row2 + b.row2}; }
Mat3 outer(Vec3 a, Vec3 b) { return {a.x * b, a.y * b, a.z * b}; }
Mat3 identity() { return {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}; }

// P = -[dW]x - (W W^T - |W|^2 I): the centrifugal and Euler terms, linear in r.
Mat3 position_map(const FrameTerms& f) {
  const Vec3& w = f.angular_velocity;
  return sum(scaled(-1.0, cross_matrix(f.angular_acceleration)),
             sum(scaled(-1.0, outer(w, w)), scaled(dot(w, w), identity())));
}

// Whether the frame rotates or is spun up: W or dW not exactly zero.
bool rotates(const FrameTerms& f) {
  const Vec3 &w = f.angular_velocity, &dw = f.angular_acceleration;
  return w.x != 0 || w.y != 0 || w.z != 0 || dw.x != 0 || dw.y != 0 || dw.z != 0;
}

}  // namespace

KickDriftTerms kick_drift_terms(const FrameTerms& frame, double dt) {
  KickDriftTerms t;
  t.a0 = frame.gravity - frame.origin_acceleration;
  t.position = position_map(frame);
  t.velocity = scaled(-2.0, cross_matrix(frame.angular_velocity));
  t.dt = dt;
  t.rotating = rotates(frame);
  t.frame_spin = frame.angular_velocity;
  t.frame_spin_up = frame.angular_acceleration;
  return t;
}

ClosingKickTerms closing_kick_terms(const FrameTerms& frame, double dt) {
  ClosingKickTerms t;
  t.a0 = frame.gravity - frame.origin_acceleration;
  t.position = position_map(frame);
  const Vec3 c = dt * frame.angular_velocity;
  t.solve = scaled(1.0 / (1.0 + dot(c, c)), sum(sum(identity(), scaled(-1.0, cross_matrix(c))), outer(c, c)));
  t.half_dt = 0.5 * dt;
  t.rotating = rotates(frame);
  t.spin_solve_axis = t.half_dt * frame.angular_velocity;
  t.frame_spin_up = frame.angular_acceleration;
  t.spin_solve_axis_sq = dot(t.spin_solve_axis, t.spin_solve_axis);
  t.spin_solve_norm = 1.0 / (1.0 + t.spin_solve_axis_sq);
  return t;
}

}  // namespace millfire
