#pragma once
// What the frictional forces leave for the partners of the grain-grain contacts
// (kernels/frictional_forces.hpp). Each contact is evaluated once, by the place of the list
// that owns it (kernels/contact_history.hpp): the owner's grain adds it to its own force
// and writes its result, as the partner sees it, at the partner's place of the pair; a
// second pass adds those to each grain's force, reading nothing of another row.
//   value     per place not owning its pair: the force (0..2) and the torque (3..5) on the
//             row's grain; written while in reach
//   in_reach  per place: owner_in_reach / partner_in_reach where the pair was in reach at
//             the last evaluation, else 0 (both places set and cleared together, by the
//             owner; every place of a new layout starts at 0)
#include <Kokkos_Core.hpp>
#include <cstddef>
#include <cstdint>

#include "view_bytes.hpp"

namespace millfire {

template <class MemorySpace>
struct PairResults {
  Kokkos::View<double* [6], Kokkos::LayoutRight, MemorySpace> value;
  Kokkos::View<int*, MemorySpace> in_reach;  // int, not char: a char store may alias anything
  static constexpr int owner_in_reach = 1, partner_in_reach = 2;

  // For a new layout of `places` places: no pair in reach. The Views are kept while they
  // are large enough (reallocating on a GPU would synchronise it with the host).
  template <class ExecSpace>
  void reset(const ExecSpace& exec, std::size_t places) {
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

  std::size_t device_bytes() const { return view_bytes(value, in_reach); }
};

}  // namespace millfire
