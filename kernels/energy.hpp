#pragma once
// Energy bookkeeping for tests and settling: kinetic energy (vial frame; with the spins'
// when the bodies rotate), potential energy in the frame's gravity, and the elastic energy
// stored in the contacts (each pair law's, kernels/normal_law.hpp, with the cohesion's
// potential, kernels/cohesion_law.hpp), over each body's contacts in the order of
// kernels/contact_traversal.hpp.
#include <Kokkos_Core.hpp>

#include "contact_forces.hpp"
#include "contact_traversal.hpp"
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
// The elastic energy at overlap d of pair type t (0 where not touching), with its R*.
KOKKOS_INLINE_FUNCTION double spring(const ContactLaws& laws, PairType t, double m_star, double overlap,
                                     double effective_radius) {
  return overlap > 0 ? laws.elastic_energy(t, m_star, overlap, [=] { return effective_radius; }) : 0.0;
}

// The cohesion's potential energy at overlap d: -k times the area's integral over the
// overlap, zero where the surfaces part (0 apart or without cohesion).
template <class Shape>
KOKKOS_INLINE_FUNCTION double cohesive_energy(const ContactLaws& laws, PairType t, double overlap, const Shape& shape) {
  const CohesionLaw& c = laws[t].cohesion;
  return overlap > 0 && c.on() ? -c.energy_density * shape.area_integral(overlap) : 0.0;
}

// The elastic energy of one body's contacts (a grain, or ball `self`), added to `el`: a
// pair of grains or of balls half from each side.
template <class Bodies>
struct ElasticEnergySum {
  const ContactLaws& laws;
  const Bodies& powder;
  const Bodies& balls;
  PairType wall_type;
  int self;  // the ball's index; -1: a grain
  double a, m;
  double& el;

  template <class Shape>
  KOKKOS_FORCEINLINE_FUNCTION void wall(WallPart, const WallContact& c, const Shape& shape) {
    el += spring(laws, wall_type, m, c.overlap, shape()) + cohesive_energy(laws, wall_type, c.overlap, shape);
  }
  KOKKOS_FORCEINLINE_FUNCTION void grain(int j, const SpherePair& p) {
    const double aj = powder.radius(j);
    const double overlap = p.reach - kmath::sqrt(p.dist_sq);
    el +=
        0.5 * (spring(laws, PairType::particle_particle, reduced_mass(m, powder.mass(j)), overlap, a * aj / (a + aj)) +
               cohesive_energy(laws, PairType::particle_particle, overlap, SphereContactShape{a, aj, p.reach}));
  }
  KOKKOS_FORCEINLINE_FUNCTION void ball(int o, const SpherePair& p) {
    const double ao = balls.radius(o);
    const double overlap = p.reach - kmath::sqrt(p.dist_sq);
    const PairType t = self < 0 ? laws.for_ball(PairType::ball_particle, o) : laws.for_balls(self, o);
    const double e = spring(laws, t, reduced_mass(m, balls.mass(o)), overlap, a * ao / (a + ao)) +
                     cohesive_energy(laws, t, overlap, SphereContactShape{a, ao, p.reach});
    el += self < 0 ? e : 0.5 * e;
  }
};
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
        const double mi = powder.mass(i);
        g -= mi * dot(gravity, row(powder.position, i));
        ElasticEnergySum<BodyViews<MemorySpace>> sum{model.laws, powder,           balls, PairType::particle_vial,
                                                     -1,         powder.radius(i), mi,    el};
        visit_grain_contacts(model.vial, powder, balls, list, i, sum);
      },
      gravitational, elastic);
  double ball_g = 0, ball_el = 0;
  Kokkos::parallel_reduce(
      "millfire::energy::balls", light_policy(exec, n_balls),
      KOKKOS_LAMBDA(int b, double& g, double& el) {
        using namespace detail;
        const double mb = balls.mass(b);
        g -= mb * dot(gravity, row(balls.position, b));
        ElasticEnergySum<BodyViews<MemorySpace>> sum{
            model.laws, powder, balls, model.laws.for_ball(PairType::ball_vial, b), b, balls.radius(b), mb, el};
        visit_ball_contacts(model.vial, balls, b, sum);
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
