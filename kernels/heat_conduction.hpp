#pragma once
// The heat (docs/model.md section 12): conduction through the contacts and the contacts'
// dissipated energy, in every grain's and ball's temperature. Each touching pair exchanges
// the power
//   Q_ij = H_ij (T_j - T_i),   H_ij = 2 k_eff a_c,   k_eff = 2 k_i k_j / (k_i + k_j),
//   a_c = sqrt(R* delta)
// (the constriction conductance of a circular contact of radius a_c between two solids,
// Batchelor and O'Brien's static contact; a_c Hertz's contact radius at the overlap delta);
// grain-grain, grain-ball, grain-wall and ball-wall alike; the vial's walls at a fixed
// temperature, or a lumped body of heat capacity C_v. The conducted rises are advanced
// explicitly,
//   rise_i(t + dt) = rise_i(t) + dt sum_j Q_ij / (m_i c_i),
// every flow read from the temperatures at t and the overlaps of the step's force
// evaluation. A grain's temperature is the reaction's map plus its conducted rise plus, where
// the dissipation heats, its dose (its shares of its contacts' dissipated energy,
// kernels/dissipation.hpp) over its heat capacity,
//   T_i = T0 + alpha_i (T_max - T0) + rise_i + D_i / (m_i c_i),
// so that a grain nothing heats follows the map exactly; a ball's is T0 + rise_b + D_b/(m_b c_b).
// Each body sums its own flows in the traversal's order (kernels/contact_traversal.hpp), the
// balls' grain flows in fixed chunks of grains: no atomics, the same bits on every backend;
// H_ij is computed alike from both sides, so Q_ji = -Q_ij exactly.
#include <Kokkos_Core.hpp>

#include "contact_traversal.hpp"
#include "dissipation.hpp"
#include "grain_policy.hpp"
#include "kernel_math.hpp"
#include "particle_state.hpp"
#include "reaction.hpp"

namespace millfire {

// k_eff of two conductivities in series, W/(m K).
KOKKOS_INLINE_FUNCTION double series_conductivity(double k1, double k2) { return 2 * k1 * k2 / (k1 + k2); }

// H of a contact, W/K: k_eff, R* and the overlap (> 0).
KOKKOS_INLINE_FUNCTION double contact_conductance(double k_eff, double r_star, double overlap) {
  return 2 * k_eff * kmath::sqrt(r_star * overlap);
}

// H of two touching spheres of radii a1 and a2 at their pair's geometry: the same bits
// from either side (a1 a2 and a1 + a2 commute; a grain-ball pair is taken grain first on
// both sides).
KOKKOS_FORCEINLINE_FUNCTION double sphere_conductance(double k_eff, double a1, double a2, const SpherePair& p) {
  return contact_conductance(k_eff, a1 * a2 / (a1 + a2), p.reach - kmath::sqrt(p.dist_sq));
}

// The constants the conduction reads; per ball, in ThermalState's Views.
struct ThermalModel {
  double powder_conductivity = 0;   // k of the grains' material, W/(m K)
  double powder_heat_capacity = 0;  // c_p of the grains' material, J/(kg K)
  double vial_conductivity = 0;     // k of the vial's material
  double vial_temperature = 0;      // the walls', K: held, or the lumped vial's at the start
  double vial_heat_capacity = 0;    // C_v, J/K: 0, the vial held at vial_temperature
  double initial_temperature = 0;   // T0: a ball's temperature before any heat
  bool dissipation_heats = false;   // the bodies' doses heat them (the tally on)
};

// The temperatures the heat carries and its scratch. Off (empty) unless the heat is on.
template <class MemorySpace>
struct ThermalState {
  using view = Kokkos::View<double*, MemorySpace>;
  view powder_rise;                              // per grain: its conducted rise, K
  view balls_rise;                               // per ball: its conducted rise, K
  view balls_temperature;                        // per ball, K: T0 + rise + dose / (m c_p), as the last step left it
  view balls_conductivity, balls_heat_capacity;  // per ball: its material's k and c_p
  view vial;  // (0) the lumped vial's conducted rise, (1) its temperature (held: vial_temperature), K
  view powder_flow, balls_flow;            // per body: the step's sum_j Q_ij, W (scratch)
  view powder_wall_flow, balls_wall_flow;  // per body: the part through the walls, W (scratch, lumped vial)
  Kokkos::View<double**, Kokkos::LayoutRight, MemorySpace> ball_partial;     // (grain chunk, ball) flows (scratch)
  Kokkos::View<double* [2], Kokkos::LayoutRight, MemorySpace> vial_partial;  // (grain chunk): wall flows, doses
  ThermalModel model;

  ThermalState() = default;
  ThermalState(int grains, int n_balls, const ThermalModel& m)
      : powder_rise("millfire::thermal::powder_rise", grains), balls_rise("millfire::thermal::balls_rise", n_balls),
        balls_temperature("millfire::thermal::balls_temperature", n_balls),
        balls_conductivity("millfire::thermal::balls_conductivity", n_balls),
        balls_heat_capacity("millfire::thermal::balls_heat_capacity", n_balls), vial("millfire::thermal::vial", 2),
        powder_flow("millfire::thermal::powder_flow", grains), balls_flow("millfire::thermal::balls_flow", n_balls),
        ball_partial("millfire::thermal::ball_partial", dissipation_chunks(grains), n_balls), model(m) {
    Kokkos::deep_copy(balls_temperature, m.initial_temperature);
    Kokkos::deep_copy(Kokkos::subview(vial, 1), m.vial_temperature);
    if (lumped_vial()) {
      powder_wall_flow = view("millfire::thermal::powder_wall_flow", grains);
      balls_wall_flow = view("millfire::thermal::balls_wall_flow", n_balls);
      vial_partial = decltype(vial_partial)("millfire::thermal::vial_partial", dissipation_chunks(grains));
    }
  }
  bool on() const { return model.powder_heat_capacity > 0; }
  KOKKOS_INLINE_FUNCTION bool lumped_vial() const { return model.vial_heat_capacity > 0; }
};

namespace detail {
// The flows into one grain: the walls at the vial's temperature, the grains it touches,
// the balls.
template <class MemorySpace>
struct GrainHeatFlows {
  const BodyViews<MemorySpace>& powder;
  const BodyViews<MemorySpace>& balls;
  const ThermalState<MemorySpace>& thermal;
  const Kokkos::View<double*, MemorySpace>& temperature;
  double a, t;  // the grain's radius and temperature
  double flow = 0, wall_flow = 0;

  template <class Shape>
  KOKKOS_FORCEINLINE_FUNCTION void wall(WallPart, const WallContact& c, const Shape& shape) {
    if (c.overlap <= 0) return;
    const ThermalModel& m = thermal.model;
    const double k = series_conductivity(m.powder_conductivity, m.vial_conductivity);
    const double q = contact_conductance(k, shape(), c.overlap) * (thermal.vial(1) - t);
    flow += q;
    wall_flow += q;
  }
  KOKKOS_FORCEINLINE_FUNCTION void grain(int j, const SpherePair& p) {
    flow += sphere_conductance(thermal.model.powder_conductivity, a, powder.radius(j), p) * (temperature(j) - t);
  }
  KOKKOS_FORCEINLINE_FUNCTION void ball(int b, const SpherePair& p) {
    if (!p.touching()) return;
    const double k = series_conductivity(thermal.model.powder_conductivity, thermal.balls_conductivity(b));
    flow += sphere_conductance(k, a, balls.radius(b), p) * (thermal.balls_temperature(b) - t);
  }
};

// The flows into one ball: the walls, the other balls (its grains' are summed apart).
template <class MemorySpace>
struct BallHeatFlows {
  const BodyViews<MemorySpace>& balls;
  const ThermalState<MemorySpace>& thermal;
  int self;
  double a, t;
  double flow = 0, wall_flow = 0;

  template <class Shape>
  KOKKOS_FORCEINLINE_FUNCTION void wall(WallPart, const WallContact& c, const Shape& shape) {
    if (c.overlap <= 0) return;
    const double k = series_conductivity(thermal.balls_conductivity(self), thermal.model.vial_conductivity);
    const double q = contact_conductance(k, shape(), c.overlap) * (thermal.vial(1) - t);
    flow += q;
    wall_flow += q;
  }
  KOKKOS_FORCEINLINE_FUNCTION void ball(int o, const SpherePair& p) {
    if (!p.touching()) return;
    const double k = series_conductivity(thermal.balls_conductivity(self), thermal.balls_conductivity(o));
    flow += sphere_conductance(k, a, balls.radius(o), p) * (thermal.balls_temperature(o) - t);
  }
};
}  // namespace detail

// Every body's flow sum_j Q_ij at the present positions and temperatures (the grains' in
// state.reaction.temperature), into thermal.powder_flow and thermal.balls_flow.
template <class ExecSpace, class MemorySpace, class Rows>
void conduct_heat(const ExecSpace& exec, const SystemState<MemorySpace>& state, const Rows& list,
                  const VialGeometry& vial, const ThermalState<MemorySpace>& thermal) {
  const auto powder = state.powder;
  const auto balls = state.balls;
  const auto temperature = state.reaction.temperature;
  const int n = powder.size(), n_balls = balls.size();
  Kokkos::parallel_for(
      "millfire::thermal::grain_flows", grain_policy(exec, n), KOKKOS_LAMBDA(int i) {
        detail::GrainHeatFlows<MemorySpace> v{powder, balls, thermal, temperature, powder.radius(i), temperature(i)};
        visit_grain_contacts(vial, powder, balls, list, i, v);
        thermal.powder_flow(i) = v.flow;
        if (thermal.lumped_vial()) thermal.powder_wall_flow(i) = v.wall_flow;
      });
  if (n_balls == 0) return;
  const auto partial = thermal.ball_partial;
  const int chunks = static_cast<int>(partial.extent(0));
  Kokkos::parallel_for(
      "millfire::thermal::ball_grain_chunks", light_policy(exec, chunks), KOKKOS_LAMBDA(int c) {
        const int end = kmath::min(n, (c + 1) * dissipation_chunk);
        for (int b = 0; b < n_balls; ++b) {
          const double ab = balls.radius(b), tb = thermal.balls_temperature(b);
          const double k = series_conductivity(thermal.model.powder_conductivity, thermal.balls_conductivity(b));
          double sum = 0;
          for (int i = c * dissipation_chunk; i < end; ++i) {
            const double a = powder.radius(i);
            const SpherePair p = sphere_pair(detail::row(powder.position, i), a, balls, b);
            if (p.touching()) sum += sphere_conductance(k, a, ab, p) * (temperature(i) - tb);
          }
          partial(c, b) = sum;
        }
      });
  Kokkos::parallel_for(
      "millfire::thermal::ball_flows", light_policy(exec, n_balls), KOKKOS_LAMBDA(int b) {
        detail::BallHeatFlows<MemorySpace> v{balls, thermal, b, balls.radius(b), thermal.balls_temperature(b)};
        visit_ball_contacts(vial, balls, b, v);
        double flow = v.flow;
        for (int c = 0; c < chunks; ++c) flow += partial(c, b);
        thermal.balls_flow(b) = flow;
        if (thermal.lumped_vial()) thermal.balls_wall_flow(b) = v.wall_flow;
      });
}

// The flows of conduct_heat over dt added to every body's conducted rise, and its
// temperature at t + dt: a grain's the reaction's map at its conversion plus the rise plus,
// where the dissipation heats, its dose in `tally` over m c_p; a ball's likewise from T0.
template <class ExecSpace, class MemorySpace>
void warm_bodies(const ExecSpace& exec, const SystemState<MemorySpace>& state, const ThermalState<MemorySpace>& thermal,
                 const ReactionModel& reaction, const DissipationTally<MemorySpace>& tally, double dt) {
  const auto powder = state.powder;
  const auto balls = state.balls;
  const auto r = state.reaction;
  const auto powder_dose = tally.powder, balls_dose = tally.balls;
  const bool heats = thermal.model.dissipation_heats && tally.on();
  const double c_p = thermal.model.powder_heat_capacity, initial = thermal.model.initial_temperature;
  Kokkos::parallel_for(
      "millfire::thermal::warm_powder", grain_policy(exec, powder.size()), KOKKOS_LAMBDA(int i) {
        const double capacity = powder.mass(i) * c_p;
        const double rise = thermal.powder_rise(i) + dt * thermal.powder_flow(i) / capacity;
        thermal.powder_rise(i) = rise;
        double t = reaction.temperature(r.conversion(i)) + rise;
        if (heats) t += (powder_dose(i, 0) + powder_dose(i, 1) + powder_dose(i, 2)) / capacity;
        r.temperature(i) = t;
      });
  if (balls.size() > 0)
    Kokkos::parallel_for(
        "millfire::thermal::warm_balls", light_policy(exec, balls.size()), KOKKOS_LAMBDA(int b) {
          const double capacity = balls.mass(b) * thermal.balls_heat_capacity(b);
          const double rise = thermal.balls_rise(b) + dt * thermal.balls_flow(b) / capacity;
          thermal.balls_rise(b) = rise;
          double t = initial + rise;
          if (heats) t += (balls_dose(b, 0) + balls_dose(b, 1) + balls_dose(b, 2)) / capacity;
          thermal.balls_temperature(b) = t;
        });
  if (!thermal.lumped_vial()) return;
  // The lumped vial: what the walls' contacts conduct out of the bodies, and, where the
  // dissipation heats, its halves of them (each equal to the body's vial share), summed in
  // fixed chunks of grains and then in order.
  const auto partial = thermal.vial_partial;
  const int n = powder.size(), n_balls = balls.size(), chunks = static_cast<int>(partial.extent(0));
  Kokkos::parallel_for(
      "millfire::thermal::vial_chunks", light_policy(exec, chunks), KOKKOS_LAMBDA(int c) {
        const int end = kmath::min(n, (c + 1) * dissipation_chunk);
        double flow = 0, dose = 0;
        for (int i = c * dissipation_chunk; i < end; ++i) {
          flow += thermal.powder_wall_flow(i);
          if (heats) dose += powder_dose(i, static_cast<int>(GrainPartner::vial));
        }
        partial(c, 0) = flow;
        partial(c, 1) = dose;
      });
  const double vial_capacity = thermal.model.vial_heat_capacity, vial_start = thermal.model.vial_temperature;
  Kokkos::parallel_for(
      "millfire::thermal::warm_vial", light_policy(exec, 1), KOKKOS_LAMBDA(int) {
        double flow = 0, dose = 0;
        for (int c = 0; c < chunks; ++c) {
          flow += partial(c, 0);
          dose += partial(c, 1);
        }
        for (int b = 0; b < n_balls; ++b) {
          flow += thermal.balls_wall_flow(b);
          if (heats) dose += balls_dose(b, static_cast<int>(BallPartner::vial));
        }
        const double rise = thermal.vial(0) - dt * flow / vial_capacity;
        thermal.vial(0) = rise;
        thermal.vial(1) = vial_start + rise + dose / vial_capacity;
      });
}

}  // namespace millfire
