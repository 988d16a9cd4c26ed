#pragma once
// What the frictional forces leave for the partners of the grain-grain contacts
// (kernels/frictional_forces.hpp). Each contact is evaluated once, by the place of the list
// that owns it (kernels/pair_ownership.hpp): the owner's grain adds it to its own force and
// writes its result, as the partner sees it, into the partner's slot of the pair; a second
// pass adds each grain's slots to its force, reading nothing of another row.
//   first        per grain + 1: row i's slots are first(i) .. first(i + 1) - 1, one per place
//                of its row that does not own its pair, in row order
//   slot         per place: at a place owning a pair that the partner's row lists too, the
//                partner's slot for it; else -1
//   value        per slot: the force (0..2) and the torque (3..5) on the slot's grain,
//                written while in reach
//   share        per slot, while the dissipation is accounted (kernels/dissipation.hpp): the
//                partner's half of the contact's dissipation in the step, written while in reach
//   in_reach     per slot: 1 where the pair was in reach at the last evaluation, else 0
//   reach_marks  per grain: bit k set where place k of its row (k < 64) owns a pair that
//                was in reach at the last evaluation, so that the owner writes the
//                partner's mark only when the pair comes into or leaves reach (from place
//                64 on it writes the mark every time)
// Each pair listed in both rows has one owning and one other place, so there are at most
// half as many slots as places.
#include <Kokkos_Core.hpp>
#include <cstddef>
#include <cstdint>
#include <string>

#include "grain_policy.hpp"
#include "neighbor_list.hpp"
#include "pair_ownership.hpp"
#include "table_rows.hpp"
#include "vec3.hpp"
#include "view_bytes.hpp"

namespace millfire {

template <class MemorySpace>
struct PairResults {
  using index_view = Kokkos::View<int*, MemorySpace>;
  index_view first, slot;
  Kokkos::View<double* [6], Kokkos::LayoutRight, MemorySpace> value;
  Kokkos::View<double*, MemorySpace> share;  // empty unless with_shares
  index_view in_reach;                       // int, not char: a char store may alias anything
  Kokkos::View<std::uint64_t*, MemorySpace> reach_marks;
  bool with_shares = false;  // lay out `share` too (the dissipation is accounted)

  // The slots of a new layout of the list (`rows`, with each place's other place and each
  // row's count of owning places), no pair in reach. The Views are kept while they are
  // large enough (reallocating on a GPU would synchronise it with the host).
  template <class ExecSpace>
  void lay_out(const ExecSpace& exec, const NeighborRows<MemorySpace>& rows, const index_view& other_place,
               const index_view& owned_count) {
    const int n = static_cast<int>(rows.count.extent(0));
    const std::size_t places = rows.entries.extent(0), slots = places / 2 + 1;
    sized(value, slots, "millfire::pairs::value");
    if (with_shares) sized(share, slots, "millfire::pairs::share");
    sized(first, n + 1, "millfire::pairs::first");
    sized(slot, places, "millfire::pairs::slot");
    zeroed(exec, in_reach, slots, "millfire::pairs::in_reach");
    zeroed(exec, reach_marks, n, "millfire::pairs::reach_marks");
    const auto first_of = first, slot_of = slot;
    Kokkos::parallel_scan(
        "millfire::pairs::first", light_policy(exec, n), KOKKOS_LAMBDA(int i, int& sum, bool final) {
          if (final) first_of(i) = sum;
          sum += rows.count(i) - owned_count(i);
          if (final && i == n - 1) first_of(n) = sum;
        });
    if (n == 0) Kokkos::deep_copy(exec, first, 0);
    Kokkos::deep_copy(exec, slot, -1);
    Kokkos::parallel_for(
        "millfire::pairs::slots", light_policy(exec, n), KOKKOS_LAMBDA(int i) {
          int next = first_of(i);
          for (int place = rows.start(i), end = place + rows.count(i); place < end; ++place) {
            const int other = other_place(place);
            if (!owns_pair(i, rows.entries(place), other)) slot_of(other) = next++;
          }
        });
  }

  // Grain i's force and torque with the contacts that other grains own added from its
  // slots, in row order (those in reach).
  template <class Bodies>
  KOKKOS_FORCEINLINE_FUNCTION void add_to(const Bodies& powder, int i) const {
    bool any = false;
    Vec3 f, torque;
    for (int s = first(i), end = first(i + 1); s < end; ++s) {
      if (!in_reach(s)) continue;
      if (!any) {
        f = detail::row_at(powder.force, i, 0);
        torque = detail::row_at(powder.torque, i, 0);
        any = true;
      }
      f = f + detail::row_at(value, s, 0);
      torque = torque + detail::row_at(value, s, 3);
    }
    if (!any) return;
    detail::store_at(powder.force, i, 0, f);
    detail::store_at(powder.torque, i, 0, torque);
  }

  // The partners' halves of the dissipation of the contacts that other grains own, added
  // to grain i's shares (`tally`'s grain column), in row order.
  template <class Table>
  KOKKOS_FORCEINLINE_FUNCTION void add_shares_to(const Table& tally, int i) const {
    double sum = 0;
    for (int s = first(i), end = first(i + 1); s < end; ++s)
      if (in_reach(s)) sum += share(s);
    if (sum != 0) tally(i, 0) += sum;
  }

  std::size_t device_bytes() const { return view_bytes(first, slot, value, share, in_reach, reach_marks); }

 private:
  template <class V>
  static void sized(V& v, std::size_t size, const char* label) {
    if (v.extent(0) >= size) return;
    v = V();
    v = V(Kokkos::view_alloc(Kokkos::WithoutInitializing, std::string(label)), size);
  }
  template <class ExecSpace, class V>
  static void zeroed(const ExecSpace& exec, V& v, std::size_t size, const char* label) {
    if (v.extent(0) < size) {
      v = V();
      v = V(std::string(label), size);
    } else {
      Kokkos::deep_copy(exec, v, 0);
    }
  }
};

}  // namespace millfire
