#pragma once
// The powder stored in space order. A grain's neighbours are read through the list by
// index; with grains numbered as they were placed, those reads land anywhere in memory, and
// with two threads half of them in the other core's cache. Every few list builds the
// simulation renumbers the grains along a Morton (Z-order) curve through the grid's cells,
// in blocks of a few cells, so that neighbours in space are mostly neighbours in memory
// along all three axes. (The grid's own slot order is by cell along x only, and its
// buckets fold far-apart cells together: at 2e6 grains a grain's neighbours in z were
// megabytes away.)
// The grains keep their identity through `original_id`, which every host-side reader
// (outputs, ignite, restore) goes through. The new order depends only on the positions,
// so every backend renumbers alike and runs stay the same across backends.
#include <Kokkos_Core.hpp>
#include <cstdint>
#include <type_traits>

#include "cell_grid.hpp"
#include "counting_sort.hpp"
#include "grain_policy.hpp"
#include "view_bytes.hpp"

namespace millfire {

// The 21 low bits of v spread to every third bit.
KOKKOS_INLINE_FUNCTION std::uint64_t spread_to_every_third_bit(std::uint32_t v) {
  std::uint64_t x = v & 0x1fffffu;
  x = (x | x << 32) & 0x1f00000000ffffull;
  x = (x | x << 16) & 0x1f0000ff0000ffull;
  x = (x | x << 8) & 0x100f00f00f00f00full;
  x = (x | x << 4) & 0x10c30c30c30c30c3ull;
  x = (x | x << 2) & 0x1249249249249249ull;
  return x;
}

// Position of cell (ix, iy, iz) along the Morton curve.
KOKKOS_INLINE_FUNCTION std::uint64_t morton_code(int ix, int iy, int iz) {
  return spread_to_every_third_bit(static_cast<std::uint32_t>(ix)) |
         spread_to_every_third_bit(static_cast<std::uint32_t>(iy)) << 1 |
         spread_to_every_third_bit(static_cast<std::uint32_t>(iz)) << 2;
}

// The grains in Morton order of their cells (new index k holds grain order(k)): the curve
// cut into about n/2 blocks of equal length (a block: a box of a few cells), the grains of
// a block in their current order. Depends only on the positions and the current order.
// Written into `order` (size n) with `block_start` as scratch, both resized as needed.
template <class ExecSpace, class PositionView>
void space_filling_order_into(const ExecSpace& exec, const PositionView& position, const GridShape& g,
                              Kokkos::View<int*, typename ExecSpace::memory_space>& order,
                              Kokkos::View<int*, typename ExecSpace::memory_space>& block_start) {
  using index_view = Kokkos::View<int*, typename ExecSpace::memory_space>;
  const int n = static_cast<int>(position.extent(0));
  int bits_per_axis = 0;  // enough for the largest cell coordinate
  while ((1 << bits_per_axis) < g.nx || (1 << bits_per_axis) < g.ny || (1 << bits_per_axis) < g.nz) ++bits_per_axis;
  int block_bits = 0;  // log2 of the number of blocks: about n / 2, at most the curve's length
  while ((2 << block_bits) < n && block_bits < 3 * bits_per_axis && block_bits < 30) ++block_bits;
  const int shift = 3 * bits_per_axis - block_bits;
  const std::size_t blocks = (std::size_t{1} << block_bits) + 1;
  if (block_start.extent(0) != blocks)
    block_start = index_view(Kokkos::view_alloc(Kokkos::WithoutInitializing, "millfire::reorder::block_start"), blocks);
  if (order.extent(0) != static_cast<std::size_t>(n))
    order = index_view(Kokkos::view_alloc(Kokkos::WithoutInitializing, "millfire::reorder::order"), n);
  sort_into_bins(
      exec, "millfire::reorder::blocks", n,
      KOKKOS_LAMBDA(int i) {
        int ix, iy, iz;
        g.cell_coordinates({position(i, 0), position(i, 1), position(i, 2)}, ix, iy, iz);
        return static_cast<int>(morton_code(ix, iy, iz) >> shift);
      },
      block_start, order);
}

template <class ExecSpace, class PositionView>
Kokkos::View<int*, typename ExecSpace::memory_space> space_filling_order(const ExecSpace& exec,
                                                                         const PositionView& position,
                                                                         const GridShape& g) {
  Kokkos::View<int*, typename ExecSpace::memory_space> order, block_start;
  space_filling_order_into(exec, position, g, order, block_start);
  return order;
}

namespace detail {
template <class To, class From>
KOKKOS_INLINE_FUNCTION void copy_row(const To& to, const From& from, int k, int f, std::integral_constant<int, 1>) {
  to(k) = from(f);
}
template <class To, class From>
KOKKOS_INLINE_FUNCTION void copy_row(const To& to, const From& from, int k, int f, std::integral_constant<int, 2>) {
  for (int c = 0; c < static_cast<int>(to.extent(1)); ++c) to(k, c) = from(f, c);
}
}  // namespace detail

// v(k) <- v(order(k)) for every row k, through a copy: in `scratch` when one is given (it
// grows to the largest View gathered), else in a transient View.
template <class ExecSpace, class View>
void gather_rows_of(const ExecSpace& exec, const Kokkos::View<int*, typename View::memory_space>& order, const View& v,
                    Kokkos::View<double*, typename View::memory_space>* scratch = nullptr) {
  if (v.extent(0) == 0) return;
  using rank = std::integral_constant<int, static_cast<int>(View::rank)>;
  using value_type = typename View::value_type;
  using unmanaged = Kokkos::View<typename View::data_type, typename View::array_layout, typename View::memory_space,
                                 Kokkos::MemoryTraits<Kokkos::Unmanaged>>;
  static_assert(alignof(value_type) <= alignof(double), "the scratch holds doubles");
  View owned;
  unmanaged copy;
  if (scratch) {
    const std::size_t doubles = (v.span() * sizeof(value_type) + sizeof(double) - 1) / sizeof(double);
    if (scratch->extent(0) < doubles)
      *scratch = Kokkos::View<double*, typename View::memory_space>(
          Kokkos::view_alloc(Kokkos::WithoutInitializing, "millfire::reorder::scratch"), doubles);
    copy = unmanaged(reinterpret_cast<value_type*>(scratch->data()), v.layout());
  } else {
    owned = View(Kokkos::view_alloc(Kokkos::WithoutInitializing, "millfire::reorder::copy"), v.layout());
    copy = owned;
  }
  Kokkos::deep_copy(exec, copy, v);
  Kokkos::parallel_for(
      "millfire::reorder::gather", light_policy(exec, v.extent(0)),
      KOKKOS_LAMBDA(int k) { detail::copy_row(v, copy, k, order(k), rank{}); });
}

template <class ExecSpace, class... Views>
void gather_rows(const ExecSpace& exec, const Kokkos::View<int*, typename ExecSpace::memory_space>& order,
                 const Views&... views) {
  (gather_rows_of(exec, order, views), ...);
}

// The renumbering's Views, kept from one reorder to the next on a GPU, where freeing device
// memory synchronises the device (a reorder allocated and freed a dozen Views). The host
// backends keep only the order and allocate the copies as they go (24 bytes a grain less).
template <class MemorySpace>
class SpaceOrdering {
 public:
  using index_view = Kokkos::View<int*, MemorySpace>;
  static constexpr bool keeps_scratch = !Kokkos::SpaceAccessibility<Kokkos::HostSpace, MemorySpace>::accessible;

  template <class ExecSpace, class PositionView>
  const index_view& order(const ExecSpace& exec, const PositionView& position, const GridShape& g) {
    space_filling_order_into(exec, position, g, order_, block_start_);
    return order_;
  }
  // Every view v: v(k) <- v(order(k)), with the last order().
  template <class ExecSpace, class... Views>
  void gather(const ExecSpace& exec, const Views&... views) {
    (gather_rows_of(exec, order_, views, keeps_scratch ? &scratch_ : nullptr), ...);
  }
  const index_view& last_order() const { return order_; }
  std::size_t device_bytes() const { return view_bytes(order_, block_start_, scratch_); }

 private:
  index_view order_, block_start_;
  Kokkos::View<double*, MemorySpace> scratch_;
};

// id(k) = k: every grain under its own number.
template <class ExecSpace>
void number_in_index_order(const ExecSpace& exec, const Kokkos::View<int*, typename ExecSpace::memory_space>& id) {
  Kokkos::parallel_for(
      "millfire::reorder::identity", light_policy(exec, id.extent(0)), KOKKOS_LAMBDA(int k) { id(k) = k; });
}

}  // namespace millfire
