#pragma once
// What the frictional forces' pair pass leaves for the per-grain gather
// (kernels/frictional_forces.hpp). Each grain-grain contact is evaluated once, by the place
// of the list that owns it (kernels/contact_history.hpp): the owner's grain sums the
// contacts it owns as it goes, and writes each one's result, as the partner sees it, at the
// partner's place of the pair; each grain then adds its own sum and its row's results,
// reading nothing of another row.
//   value      per place not owning its pair: the force on the row's grain (0..2), n x F_t
//              (3..5), the rolling torque on the row's grain (6..8); written while in reach
//   in_reach   per place: owner_in_reach / partner_in_reach where the pair was in reach at
//              the last evaluation, else 0 (both places set and cleared together, by the
//              owner; every place of a new layout starts at 0)
//   owned_sum  per grain: the force (0..2) and torque (3..5) of the contacts it owns
#include <Kokkos_Core.hpp>
#include <cstddef>
#include <cstdint>

#include "view_bytes.hpp"

namespace millfire {

template <class MemorySpace>
struct PairResults {
  Kokkos::View<double* [9], Kokkos::LayoutRight, MemorySpace> value;
  Kokkos::View<int*, MemorySpace> in_reach;  // int, not char: a char store may alias anything
  Kokkos::View<double* [6], Kokkos::LayoutRight, MemorySpace> owned_sum;  // per grain
  static constexpr int owner_in_reach = 1, partner_in_reach = 2;

  // For a new layout of `places` places: no pair in reach. The Views are kept while they
  // are large enough (reallocating on a GPU would synchronise it with the host).
  template <class ExecSpace>
  void reset(const ExecSpace& exec, std::size_t places, std::size_t grains) {
    if (owned_sum.extent(0) != grains)
      owned_sum = decltype(owned_sum)(Kokkos::view_alloc(Kokkos::WithoutInitializing, "millfire::pairs::owned_sum"), grains);
    if (value.extent(0) < places) {
      value = decltype(value)();
      value = decltype(value)(Kokkos::view_alloc(Kokkos::WithoutInitializing, "millfire::pairs::value"), places);
    }
    if (in_reach.extent(0) < places) {
      in_reach = decltype(in_reach)();
      in_reach = decltype(in_reach)("millfire::pairs::in_reach", places);
    } else {
      Kokkos::deep_copy(exec, in_reach, 0);
    }
  }

  std::size_t device_bytes() const { return view_bytes(value, in_reach, owned_sum); }
};

}  // namespace millfire
