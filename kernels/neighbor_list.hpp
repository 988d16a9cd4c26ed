#pragma once
// Verlet neighbour list of the powder, built through the cell grid. It holds every pair
// closer than list_radius = interaction_radius + skin at build time, so that until some
// pair's separation has changed by the skin it contains every pair closer than
// interaction_radius: the contact set (and the ignition set, within d_ig) equals the
// brute-force set at every step. The rebuild test bounds that change by the two largest
// displacements relative to the powder's common drift (kernels/displacement_bound.hpp).
// Neighbours are stored in cell-traversal order, which is the same on every backend.
#include <Kokkos_Core.hpp>

#include "cell_grid.hpp"
#include "displacement_bound.hpp"

namespace millfire {

template <class MemorySpace>
class NeighborList {
 public:
  using index_view = Kokkos::View<int*, MemorySpace>;
  using neighbor_view = Kokkos::View<int**, Kokkos::LayoutRight, MemorySpace>;
  using position_view = Kokkos::View<double* [3], Kokkos::LayoutRight, MemorySpace>;
  // Positions at the last build, in single precision: the rebuild test compares a
  // displacement with skin/2 (~50 um), far above float's resolution on a vial (~10 nm).
  using reference_view = Kokkos::View<float* [3], Kokkos::LayoutRight, MemorySpace>;

  NeighborList() = default;
  NeighborList(GridShape shape, double interaction_radius, double skin)
      : grid_(shape), interaction_radius_(interaction_radius), skin_(skin) {}

  // Rebuilds the list if some pair's separation may have changed by the skin since the
  // last build. Returns true when it rebuilt.
  template <class ExecSpace>
  bool update(const ExecSpace& exec, const position_view& position) {
    if (static_cast<int>(count_.extent(0)) != static_cast<int>(position.extent(0))) {
      build(exec, position);
      return true;
    }
    return rebuild_if_moved(exec, position, measure_displacements(exec, position, drift_));
  }

  template <class ExecSpace>
  void build(const ExecSpace& exec, const position_view& position);

  // The rebuild test when the caller has measured the displacements against drift(), as
  // the step's kick-drift kernel does. A failed test is measured again against the
  // bound's own centre before the list is rebuilt (one reduction, far cheaper than a build).
  template <class ExecSpace>
  bool rebuild_if_moved(const ExecSpace& exec, const position_view& position, const DisplacementBound& bound) {
    drift_ = bound.centre();
    if (bound.largest_pair_separation_change() <= allowed_separation_change()) return false;
    const DisplacementBound centred = measure_displacements(exec, position, drift_);
    if (centred.largest_pair_separation_change() <= allowed_separation_change()) return false;
    build(exec, position);
    return true;
  }

  // Displacements since the last build, against the common shift `shift`.
  template <class ExecSpace>
  DisplacementBound measure_displacements(const ExecSpace& exec, const position_view& position, Vec3 shift) const {
    auto reference = reference_position_;
    DisplacementBound bound;
    Kokkos::parallel_reduce(
        "millfire::neighbors::displacement", Kokkos::RangePolicy<ExecSpace>(exec, 0, position.extent(0)),
        KOKKOS_LAMBDA(int i, DisplacementBound& b) {
          b.add({position(i, 0) - reference(i, 0), position(i, 1) - reference(i, 1), position(i, 2) - reference(i, 2)},
                shift);
        },
        DisplacementBoundReducer(bound));
    return bound;
  }

  // The common shift the next displacement measurement should use (zero after a build).
  Vec3 drift() const { return drift_; }

  neighbor_view neighbors() const { return neighbors_; }
  index_view neighbor_count() const { return count_; }
  reference_view reference_positions() const { return reference_position_; }
  double list_radius() const { return interaction_radius_ + skin_; }
  double interaction_radius() const { return interaction_radius_; }
  int builds() const { return builds_; }
  const CellGrid<MemorySpace>& grid() const { return grid_; }
  std::size_t device_bytes() const {
    return view_bytes(neighbors_, count_, reference_position_) + grid_.device_bytes();
  }

  // Rebuild when two displacements (against the drift) add up to the skin, less 1 um for
  // each: the float reference positions are exact to ~3e-8 m inside a 1 m vial, so no pair
  // can slip inside the interaction radius unseen.
  double allowed_separation_change() const {
    const double allowed = skin_ - 2e-6;
    return allowed > 0 ? allowed : 0.0;
  }

 private:
  CellGrid<MemorySpace> grid_;
  double interaction_radius_ = 0, skin_ = 0;
  int max_neighbors_ = 16;  // the list's width: the most neighbours of any grain, plus room
  int most_found_ = -1;      // the most neighbours of any grain at the last build
  int builds_ = 0;
  Vec3 drift_;
  neighbor_view neighbors_;
  index_view count_;
  reference_view reference_position_;
};

template <class MemorySpace>
template <class ExecSpace>
void NeighborList<MemorySpace>::build(const ExecSpace& exec, const position_view& position) {
  const int n = static_cast<int>(position.extent(0));
  grid_.rebuild(exec, position);
  if (static_cast<int>(count_.extent(0)) != n) {
    count_ = index_view("millfire::neighbors::count", n);
    reference_position_ = reference_view("millfire::neighbors::reference_position", n);
  }
  constexpr int room = 2;
  const GridShape g = grid_.shape();
  const double radius_sq = list_radius() * list_radius();
  const CellSearch<MemorySpace> cells = grid_.search();
  auto count = count_;
  auto reference = reference_position_;
  // The width follows the need both ways: it grows when a grain has more neighbours than
  // fit, and shrinks to the last build's need plus room when that is under two thirds of
  // the width (a powder that has spread out), so memory tracks the state rather than its
  // worst moment; the margin keeps a fluctuating need from reallocating at every build.
  if (most_found_ >= 0 && 3 * (most_found_ + room) < 2 * max_neighbors_) max_neighbors_ = most_found_ + room;
  for (;;) {
    if (static_cast<int>(neighbors_.extent(0)) != n || static_cast<int>(neighbors_.extent(1)) != max_neighbors_)
      neighbors_ = neighbor_view(Kokkos::view_alloc(Kokkos::WithoutInitializing, "millfire::neighbors::list"), n,
                                 max_neighbors_);
    auto list = neighbors_;
    const int capacity = max_neighbors_;
    int most = 0;
    // Over the grid's slots rather than the particle index: consecutive work items are
    // neighbours in space and read the same runs of slots.
    Kokkos::parallel_reduce(
        "millfire::neighbors::build", Kokkos::RangePolicy<ExecSpace>(exec, 0, n),
        KOKKOS_LAMBDA(int a, int& most_found) {
          const int i = cells.slot_particle(a);
          const Vec3 ri{cells.slot_position(a, 0), cells.slot_position(a, 1), cells.slot_position(a, 2)};
          int ix, iy, iz;
          g.cell_coordinates(ri, ix, iy, iz);
          int found = 0;
          cells.for_each_near(ix, iy, iz, [&](int j, const Vec3& rj) {
            if (j == i) return;
            const Vec3 d = ri - rj;
            if (dot(d, d) < radius_sq) {
              if (found < capacity) list(i, found) = j;
              ++found;
            }
          });
          count(i) = found;
          if (found > most_found) most_found = found;
          reference(i, 0) = static_cast<float>(ri.x);
          reference(i, 1) = static_cast<float>(ri.y);
          reference(i, 2) = static_cast<float>(ri.z);
        },
        Kokkos::Max<int>(most));
    most_found_ = most;
    if (most <= max_neighbors_) break;
    max_neighbors_ = most + room;  // grow and rebuild: a dense pack needs more room
  }
  drift_ = Vec3{};
  ++builds_;
}

}  // namespace millfire
