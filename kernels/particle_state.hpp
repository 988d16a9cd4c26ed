#pragma once
// The state of the powder and of the balls, as Kokkos Views named after the physics.
// Everything is in the vial frame (docs/model.md section 2), SI units.
#include <Kokkos_Core.hpp>
#include <string>

namespace millfire {

template <class MemorySpace>
struct BodyViews {
  using vector_view = Kokkos::View<double* [3], Kokkos::LayoutRight, MemorySpace>;
  using scalar_view = Kokkos::View<double*, MemorySpace>;

  vector_view position, velocity, force;
  scalar_view radius, mass;
  // Angular velocity relative to the vial and torque, vial-frame components: allocated
  // only when some contact has friction (empty otherwise: the bodies do not rotate).
  vector_view spin, torque;

  BodyViews() = default;
  BodyViews(const std::string& prefix, int count)
      : position(prefix + "::position", count), velocity(prefix + "::velocity", count),
        force(prefix + "::force", count), radius(prefix + "::radius", count), mass(prefix + "::mass", count) {}

  KOKKOS_INLINE_FUNCTION int size() const { return static_cast<int>(position.extent(0)); }
  void allocate_rotation(const std::string& prefix) {
    spin = vector_view(prefix + "::spin", size());
    torque = vector_view(prefix + "::torque", size());
  }
};

// Reaction state of docs/model.md section 6. ignition_time < 0 means "unreacted".
template <class MemorySpace>
struct ReactionViews {
  using scalar_view = Kokkos::View<double*, MemorySpace>;
  scalar_view ignition_time, conversion, temperature;

  ReactionViews() = default;
  ReactionViews(int count, double initial_temperature)
      : ignition_time("millfire::powder::ignition_time", count), conversion("millfire::powder::conversion", count),
        temperature("millfire::powder::temperature", count) {
    Kokkos::deep_copy(ignition_time, -1.0);
    Kokkos::deep_copy(temperature, initial_temperature);
  }
};

template <class MemorySpace>
struct SystemState {
  BodyViews<MemorySpace> powder;
  BodyViews<MemorySpace> balls;
  ReactionViews<MemorySpace> reaction;
  double time = 0;  // simulated time of the state, s
};

}  // namespace millfire
