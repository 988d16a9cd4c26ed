#pragma once
// Heat conduction through the contacts (docs/model.md section 12). Each touching pair
// exchanges the power
//   Q_ij = H_ij (T_j - T_i),   H_ij = 2 k_eff a_c,   k_eff = 2 k_i k_j / (k_i + k_j),
//   a_c = sqrt(R* delta)
// (the constriction conductance of a circular contact of radius a_c between two solids,
// Batchelor and O'Brien's static contact; a_c Hertz's contact radius at the overlap delta);
// grain-grain, grain-ball, grain-wall and ball-wall alike, the vial's walls at a fixed
// temperature. The temperatures are advanced explicitly,
//   T_i(t + dt) = T_i(t) + dt sum_j Q_ij / (m_i c_i),
// every flow read from the temperatures at t and the overlaps of the step's force
// evaluation. A grain's temperature is the reaction's map plus what conduction brought it,
//   T_i = T0 + alpha_i (T_max - T0) + rise_i,
// so that a grain nothing conducts to follows the map exactly. Each body sums its own flows
// in the traversal's order (kernels/contact_traversal.hpp), the balls' grain flows in fixed
// chunks of grains: no atomics, the same bits on every backend; H_ij is computed alike from
// both sides, so Q_ji = -Q_ij exactly.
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

// The constants the conduction reads; per ball, in ThermalState's Views.
struct ThermalModel {
  double powder_conductivity = 0;   // k of the grains' material, W/(m K)
  double powder_heat_capacity = 0;  // c_p of the grains' material, J/(kg K)
  double vial_conductivity = 0;     // k of the vial's material
  double vial_temperature = 0;      // the walls', K
};

// The temperatures the heat carries and its scratch. Off (empty) unless the heat is on.
template <class MemorySpace>
struct ThermalState {
  using view = Kokkos::View<double*, MemorySpace>;
  view powder_rise;                              // per grain: its temperature above the reaction's map, K
  view balls_temperature;                        // per ball, K
  view balls_conductivity, balls_heat_capacity;  // per ball: its material's k and c_p
  view powder_flow, balls_flow;                  // per body: the step's sum_j Q_ij, W (scratch)
  Kokkos::View<double**, Kokkos::LayoutRight, MemorySpace> ball_partial;  // (grain chunk, ball) flows (scratch)
  ThermalModel model;

  ThermalState() = default;
  ThermalState(int grains, int n_balls, const ThermalModel& m, double initial_temperature)
      : powder_rise("millfire::thermal::powder_rise", grains),
        balls_temperature("millfire::thermal::balls_temperature", n_balls),
        balls_conductivity("millfire::thermal::balls_conductivity", n_balls),
        balls_heat_capacity("millfire::thermal::balls_heat_capacity", n_balls),
        powder_flow("millfire::thermal::powder_flow", grains), balls_flow("millfire::thermal::balls_flow", n_balls),
        ball_partial("millfire::thermal::ball_partial", dissipation_chunks(grains), n_balls), model(m) {
    Kokkos::deep_copy(balls_temperature, initial_temperature);
  }
  bool on() const { return model.powder_heat_capacity > 0; }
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
  double flow = 0;

  template <class Shape>
  KOKKOS_FORCEINLINE_FUNCTION void wall(WallPart, const WallContact& c, const Shape& shape) {
    if (c.overlap <= 0) return;
    const ThermalModel& m = thermal.model;
    const double k = series_conductivity(m.powder_conductivity, m.vial_conductivity);
    flow += contact_conductance(k, shape(), c.overlap) * (m.vial_temperature - t);
  }
  KOKKOS_FORCEINLINE_FUNCTION void grain(int j, const SpherePair& p) {
    const double aj = powder.radius(j);
    const double overlap = p.reach - kmath::sqrt(p.dist_sq);
    const double h = contact_conductance(thermal.model.powder_conductivity, a * aj / (a + aj), overlap);
    flow += h * (temperature(j) - t);
  }
  KOKKOS_FORCEINLINE_FUNCTION void ball(int b, const SpherePair& p) {
    if (!p.touching()) return;
    const double ab = balls.radius(b);
    const double k = series_conductivity(thermal.model.powder_conductivity, thermal.balls_conductivity(b));
    flow += contact_conductance(k, a * ab / (a + ab), p.reach - kmath::sqrt(p.dist_sq)) *
            (thermal.balls_temperature(b) - t);
  }
};

// The flows into one ball: the walls, the other balls (its grains' are summed apart).
template <class MemorySpace>
struct BallHeatFlows {
  const BodyViews<MemorySpace>& balls;
  const ThermalState<MemorySpace>& thermal;
  int self;
  double a, t;
  double flow = 0;

  template <class Shape>
  KOKKOS_FORCEINLINE_FUNCTION void wall(WallPart, const WallContact& c, const Shape& shape) {
    if (c.overlap <= 0) return;
    const double k = series_conductivity(thermal.balls_conductivity(self), thermal.model.vial_conductivity);
    flow += contact_conductance(k, shape(), c.overlap) * (thermal.model.vial_temperature - t);
  }
  KOKKOS_FORCEINLINE_FUNCTION void ball(int o, const SpherePair& p) {
    if (!p.touching()) return;
    const double ao = balls.radius(o);
    const double k = series_conductivity(thermal.balls_conductivity(self), thermal.balls_conductivity(o));
    flow += contact_conductance(k, a * ao / (a + ao), p.reach - kmath::sqrt(p.dist_sq)) *
            (thermal.balls_temperature(o) - t);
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
            if (p.touching())
              sum +=
                  contact_conductance(k, a * ab / (a + ab), p.reach - kmath::sqrt(p.dist_sq)) * (temperature(i) - tb);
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
      });
}

// The flows of conduct_heat over dt added to every body's temperature: each grain's rise,
// then its temperature the reaction's map at its conversion plus the rise; each ball's.
template <class ExecSpace, class MemorySpace>
void warm_bodies(const ExecSpace& exec, const SystemState<MemorySpace>& state, const ThermalState<MemorySpace>& thermal,
                 const ReactionModel& reaction, double dt) {
  const auto powder = state.powder;
  const auto balls = state.balls;
  const auto r = state.reaction;
  const double c_p = thermal.model.powder_heat_capacity;
  Kokkos::parallel_for(
      "millfire::thermal::warm_powder", grain_policy(exec, powder.size()), KOKKOS_LAMBDA(int i) {
        const double rise = thermal.powder_rise(i) + dt * thermal.powder_flow(i) / (powder.mass(i) * c_p);
        thermal.powder_rise(i) = rise;
        r.temperature(i) = reaction.temperature(r.conversion(i)) + rise;
      });
  if (balls.size() > 0)
    Kokkos::parallel_for(
        "millfire::thermal::warm_balls", light_policy(exec, balls.size()), KOKKOS_LAMBDA(int b) {
          thermal.balls_temperature(b) += dt * thermal.balls_flow(b) / (balls.mass(b) * thermal.balls_heat_capacity(b));
        });
}

}  // namespace millfire
