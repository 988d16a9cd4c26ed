#pragma once
// The powder stored in space order. A grain's neighbours are read through the list by
// index; with grains numbered as they were placed, those reads land anywhere in memory, and
// with two threads half of them in the other core's cache. Every few list builds the
// simulation renumbers the grains in the order of the cell grid's slots (cells along x
// are consecutive slots), so that neighbours in space are mostly neighbours in memory.
// The grains keep their identity through `original_id`, which every host-side reader
// (outputs, ignite, restore) goes through. The new order depends only on the positions,
// so every backend renumbers alike and runs stay the same across backends.
#include <Kokkos_Core.hpp>
#include <type_traits>

namespace millfire {

namespace detail {
template <class View>
KOKKOS_INLINE_FUNCTION void copy_row(const View& to, const View& from, int k, int f, std::integral_constant<int, 1>) {
  to(k) = from(f);
}
template <class View>
KOKKOS_INLINE_FUNCTION void copy_row(const View& to, const View& from, int k, int f, std::integral_constant<int, 2>) {
  for (int c = 0; c < static_cast<int>(to.extent(1)); ++c) to(k, c) = from(f, c);
}
}  // namespace detail

// v(k) <- v(order(k)) for every row k, through a transient copy.
template <class ExecSpace, class View>
void gather_rows_of(const ExecSpace& exec, const Kokkos::View<int*, typename View::memory_space>& order,
                    const View& v) {
  if (v.extent(0) == 0) return;
  // data_type is T* or T*[n]: the pointer is one dimension more than std::rank counts.
  using rank = std::integral_constant<int, static_cast<int>(std::rank<typename View::data_type>::value) + 1>;
  const View copy(Kokkos::view_alloc(Kokkos::WithoutInitializing, "millfire::reorder::copy"), v.layout());
  Kokkos::deep_copy(exec, copy, v);
  Kokkos::parallel_for(
      "millfire::reorder::gather", Kokkos::RangePolicy<ExecSpace>(exec, 0, v.extent(0)), KOKKOS_LAMBDA(int k) {
        detail::copy_row(v, copy, k, order(k), rank{});
      });
}

template <class ExecSpace, class... Views>
void gather_rows(const ExecSpace& exec, const Kokkos::View<int*, typename ExecSpace::memory_space>& order,
                 const Views&... views) {
  (gather_rows_of(exec, order, views), ...);
}

// id(k) = k: every grain under its own number.
template <class ExecSpace>
void number_in_index_order(const ExecSpace& exec, const Kokkos::View<int*, typename ExecSpace::memory_space>& id) {
  Kokkos::parallel_for(
      "millfire::reorder::identity", Kokkos::RangePolicy<ExecSpace>(exec, 0, id.extent(0)),
      KOKKOS_LAMBDA(int k) { id(k) = k; });
}

}  // namespace millfire
