#pragma once
// JMAE kinetics and ignition spreading (docs/model.md section 6, the paper's Eq. (2)).
//   alpha(t) = 1 - exp(-k ((t - t_i)/t_unit)^n),   T(alpha) = T0 + alpha (T_max - T0)
// An unreacted particle ignites at t when a particle j with T_j(t) >= T_ig lies closer than
// d_ig. The step first brings every burning particle to T(t), then ignites: the ignition
// kernel reads temperatures that no thread writes during it, and a particle ignited at t
// has T = T0 < T_ig, so it starts igniting others from the next step on, whatever the
// order of threads or the backend.
#include <Kokkos_Core.hpp>

#include "grain_policy.hpp"
#include "kernel_math.hpp"
#include "neighbor_list.hpp"
#include "particle_state.hpp"

namespace millfire {

// The kernels' copy of the reaction's constants; their values, defaults included, come from
// ReactionParams (core/model/parameters.hpp) through reaction_model_from.
struct ReactionModel {
  double rate_constant = 0;         // k of Eq. (2)
  double avrami_exponent = 0;       // n of Eq. (2)
  double time_unit = 0;             // t_unit, s: the unit of t in Eq. (2) (docs/model.md section 6)
  double initial_temperature = 0;   // T0, K
  double maximum_temperature = 0;   // T_max, K
  double ignition_temperature = 0;  // T_ig, K
  double ignition_distance = 0;     // d_ig, m (centre distance)
  bool thermal_spread = false;      // a grain ignites at its own T >= T_ig (the heat's), not by distance

  KOKKOS_INLINE_FUNCTION double conversion(double time_since_ignition) const {
    if (time_since_ignition <= 0) return 0.0;
    return 1.0 - kmath::exp(-rate_constant * kmath::pow(time_since_ignition / time_unit, avrami_exponent));
  }
  KOKKOS_INLINE_FUNCTION double temperature(double conversion_value) const {
    return initial_temperature + conversion_value * (maximum_temperature - initial_temperature);
  }
};

template <class MemorySpace>
KOKKOS_INLINE_FUNCTION void kinetics_of(const ReactionViews<MemorySpace>& reaction, const ReactionModel& model,
                                        double time, int i) {
  const double ti = reaction.ignition_time(i);
  if (ti < 0) return;
  const double alpha = model.conversion(time - ti);
  reaction.conversion(i) = alpha;
  reaction.temperature(i) = model.temperature(alpha);
}

// Brings every burning particle to its conversion and temperature at time t.
template <class ExecSpace, class MemorySpace>
void advance_kinetics(const ExecSpace& exec, const ReactionViews<MemorySpace>& reaction, const ReactionModel& model,
                      double time) {
  Kokkos::parallel_for(
      "millfire::reaction::kinetics", light_policy(exec, reaction.ignition_time.extent(0)),
      KOKKOS_LAMBDA(int i) { kinetics_of(reaction, model, time, i); });
}

// Ignites, at time t, every unreacted particle within d_ig of a particle at T >= T_ig; with
// the thermal spread, every unreacted particle at T >= T_ig itself (the heat's temperature,
// kernels/heat_conduction.hpp).
template <class ExecSpace, class MemorySpace, class PositionView>
void spread_ignition(const ExecSpace& exec, const ReactionViews<MemorySpace>& reaction,
                     const NeighborList<MemorySpace>& neighbors, const PositionView& position,
                     const ReactionModel& model, double time) {
  const auto ignition_time = reaction.ignition_time;
  const auto temperature = reaction.temperature;
  const auto list = neighbors.rows();
  const double reach_sq = model.ignition_distance * model.ignition_distance;
  const double ignition_temperature = model.ignition_temperature;
  const bool by_own_temperature = model.thermal_spread;
  Kokkos::parallel_for(
      "millfire::reaction::ignite", light_policy(exec, ignition_time.extent(0)), KOKKOS_LAMBDA(int i) {
        if (ignition_time(i) >= 0) return;
        if (by_own_temperature) {
          if (temperature(i) >= ignition_temperature) ignition_time(i) = time;
          return;
        }
        for (int k = 0; k < list.size(i); ++k) {
          const int j = list(i, k);
          if (temperature(j) < ignition_temperature) continue;
          const double dx = position(i, 0) - position(j, 0), dy = position(i, 1) - position(j, 1),
                       dz = position(i, 2) - position(j, 2);
          if (dx * dx + dy * dy + dz * dz < reach_sq) {
            ignition_time(i) = time;
            return;
          }
        }
      });
}

}  // namespace millfire
