#pragma once
// Energy bookkeeping for tests and settling: kinetic energy (vial frame; with the spins'
// when the bodies rotate), potential energy
// in the frame's gravity, and the elastic energy stored in the contacts (1/2 k_n d^2, or Hertz's).
#include <Kokkos_Core.hpp>

#include "contact_forces.hpp"
#include "grain_policy.hpp"
#include "spin.hpp"

namespace millfire {

struct EnergyTally {
  double kinetic = 0, gravitational = 0, elastic = 0;
  double total() const { return kinetic + gravitational + elastic; }
};

template <class ExecSpace, class MemorySpace>
double kinetic_energy(const ExecSpace& exec, const BodyViews<MemorySpace>& bodies) {
  double sum = 0;
  Kokkos::parallel_reduce(
      "millfire::energy::kinetic", light_policy(exec, bodies.size()),
      KOKKOS_LAMBDA(int i, double& e) {
        const Vec3 v = detail::row(bodies.velocity, i);
        e += 0.5 * bodies.mass(i) * dot(v, v);
      },
      sum);
  return sum;
}

namespace detail {
// R* = a1 a2 / (a1 + a2) of two spheres; a wall's (side_wall_radius, or a for a base).
KOKKOS_INLINE_FUNCTION double spring(const ContactLaws& laws, PairType t, double m_star, double overlap,
                                     double effective_radius) {
  return overlap > 0 ? laws.elastic_energy(t, m_star, overlap, [=] { return effective_radius; }) : 0.0;
}
}  // namespace detail

template <class ExecSpace, class MemorySpace>
EnergyTally energy(const ExecSpace& exec, const SystemState<MemorySpace>& state, const NeighborList<MemorySpace>& nl,
                   const ContactModel& model, Vec3 gravity) {
  const auto powder = state.powder;
  const auto balls = state.balls;
  const auto list = nl.rows();
  const int n_balls = balls.size();
  EnergyTally tally;
  double gravitational = 0, elastic = 0;
  Kokkos::parallel_reduce(
      "millfire::energy::powder", light_policy(exec, powder.size()),
      KOKKOS_LAMBDA(int i, double& g, double& el) {
        using namespace detail;
        const Vec3 ri = row(powder.position, i);
        const double ai = powder.radius(i), mi = powder.mass(i);
        g -= mi * dot(gravity, ri);
        el += spring(model.laws, PairType::particle_vial, mi, side_contact(model.vial, ri, ai).overlap,
                     side_wall_radius(ai, model.vial.radius));
        el += spring(model.laws, PairType::particle_vial, mi, base_contact(model.vial, ri, ai).overlap, ai);
        for (int k = 0; k < list.size(i); ++k) {  // each pair seen twice: half each time
          const int j = list(i, k);
          const Vec3 d = ri - row(powder.position, j);
          const double aj = powder.radius(j);
          const double overlap = ai + aj - kmath::sqrt(dot(d, d));
          el += 0.5 * spring(model.laws, PairType::particle_particle, reduced_mass(mi, powder.mass(j)), overlap,
                             ai * aj / (ai + aj));
        }
        for (int b = 0; b < n_balls; ++b) {
          const Vec3 d = ri - row(balls.position, b);
          const double ab = balls.radius(b);
          const double overlap = ai + ab - kmath::sqrt(dot(d, d));
          el += spring(model.laws, model.laws.for_ball(PairType::ball_particle, b), reduced_mass(mi, balls.mass(b)),
                       overlap, ai * ab / (ai + ab));
        }
      },
      gravitational, elastic);
  double ball_g = 0, ball_el = 0;
  Kokkos::parallel_reduce(
      "millfire::energy::balls", light_policy(exec, n_balls),
      KOKKOS_LAMBDA(int b, double& g, double& el) {
        using namespace detail;
        const Vec3 rb = row(balls.position, b);
        const double ab = balls.radius(b), mb = balls.mass(b);
        g -= mb * dot(gravity, rb);
        const PairType wall = model.laws.for_ball(PairType::ball_vial, b);
        el += spring(model.laws, wall, mb, side_contact(model.vial, rb, ab).overlap,
                     side_wall_radius(ab, model.vial.radius));
        el += spring(model.laws, wall, mb, base_contact(model.vial, rb, ab).overlap, ab);
        for (int o = 0; o < n_balls; ++o) {
          if (o == b) continue;
          const Vec3 d = rb - row(balls.position, o);
          const double ao = balls.radius(o);
          const double overlap = ab + ao - kmath::sqrt(dot(d, d));
          el += 0.5 * spring(model.laws, model.laws.for_balls(b, o), reduced_mass(mb, balls.mass(o)), overlap,
                             ab * ao / (ab + ao));
        }
      },
      ball_g, ball_el);
  tally.kinetic = kinetic_energy(exec, powder) + kinetic_energy(exec, balls);
  if (powder.spin.extent(0) > 0 || balls.spin.extent(0) > 0)
    tally.kinetic += rotational_energy(exec, powder) + rotational_energy(exec, balls);
  tally.gravitational = gravitational + ball_g;
  tally.elastic = elastic + ball_el;
  return tally;
}

}  // namespace millfire
