#pragma once
// Verlet neighbour list of the powder, built through the cell grid. It holds every pair
// closer than list_radius = interaction_radius + skin at build time, so that until some
// particle has moved by skin/2 it contains every pair closer than interaction_radius: the
// contact set (and the ignition set, within d_ig) equals the brute-force set at every step.
// Neighbours are stored in cell-traversal order, which is the same on every backend.
#include <Kokkos_Core.hpp>

#include "cell_grid.hpp"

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

  // Rebuilds the list if some particle moved by more than skin/2 since the last build.
  // Returns true when it rebuilt.
  template <class ExecSpace>
  bool update(const ExecSpace& exec, const position_view& position);

  template <class ExecSpace>
  void build(const ExecSpace& exec, const position_view& position);

  // The rebuild test when the caller already has the largest squared displacement.
  template <class ExecSpace>
  bool rebuild_if_moved(const ExecSpace& exec, const position_view& position, double max_displacement_sq) {
    if (max_displacement_sq <= rebuild_threshold_sq()) return false;
    build(exec, position);
    return true;
  }

  neighbor_view neighbors() const { return neighbors_; }
  index_view neighbor_count() const { return count_; }
  reference_view reference_positions() const { return reference_position_; }
  double list_radius() const { return interaction_radius_ + skin_; }
  double interaction_radius() const { return interaction_radius_; }
  int builds() const { return builds_; }
  const CellGrid<MemorySpace>& grid() const { return grid_; }

  // Rebuild when a grain has moved by skin/2, less 1 um: the float reference positions are
  // exact to ~3e-8 m inside a 1 m vial, so no pair can slip inside the interaction radius
  // unseen.
  double rebuild_threshold_sq() const {
    const double allowed = 0.5 * skin_ - 1e-6;
    return allowed > 0 ? allowed * allowed : 0.0;
  }

 private:
  CellGrid<MemorySpace> grid_;
  double interaction_radius_ = 0, skin_ = 0;
  int max_neighbors_ = 16;
  int builds_ = 0;
  neighbor_view neighbors_;
  index_view count_;
  reference_view reference_position_;
};

template <class MemorySpace>
template <class ExecSpace>
bool NeighborList<MemorySpace>::update(const ExecSpace& exec, const position_view& position) {
  const int n = static_cast<int>(position.extent(0));
  if (static_cast<int>(count_.extent(0)) != n) {
    build(exec, position);
    return true;
  }
  auto reference = reference_position_;
  double max_displacement_sq = 0;
  Kokkos::parallel_reduce(
      "millfire::neighbors::displacement", Kokkos::RangePolicy<ExecSpace>(exec, 0, n),
      KOKKOS_LAMBDA(int i, double& m) {
        const double dx = position(i, 0) - reference(i, 0), dy = position(i, 1) - reference(i, 1),
                     dz = position(i, 2) - reference(i, 2);
        const double d2 = dx * dx + dy * dy + dz * dz;
        if (d2 > m) m = d2;
      },
      Kokkos::Max<double>(max_displacement_sq));
  if (max_displacement_sq > rebuild_threshold_sq()) {
    build(exec, position);
    return true;
  }
  return false;
}

template <class MemorySpace>
template <class ExecSpace>
void NeighborList<MemorySpace>::build(const ExecSpace& exec, const position_view& position) {
  const int n = static_cast<int>(position.extent(0));
  grid_.rebuild(exec, position);
  if (static_cast<int>(count_.extent(0)) != n) {
    count_ = index_view("millfire::neighbors::count", n);
    reference_position_ = reference_view("millfire::neighbors::reference_position", n);
  }
  const GridShape g = grid_.shape();
  const double radius_sq = list_radius() * list_radius();
  auto start = grid_.bucket_start();
  auto members = grid_.bucket_particles();
  auto particle_cell = grid_.particle_cell();
  const unsigned mask = grid_.bucket_mask();
  auto count = count_;
  for (;;) {
    if (static_cast<int>(neighbors_.extent(0)) != n || static_cast<int>(neighbors_.extent(1)) != max_neighbors_)
      neighbors_ = neighbor_view(Kokkos::view_alloc(Kokkos::WithoutInitializing, "millfire::neighbors::list"), n,
                                 max_neighbors_);
    auto list = neighbors_;
    const int capacity = max_neighbors_;
    int most = 0;
    Kokkos::parallel_reduce(
        "millfire::neighbors::build", Kokkos::RangePolicy<ExecSpace>(exec, 0, n),
        KOKKOS_LAMBDA(int i, int& most_found) {
          const Vec3 ri{position(i, 0), position(i, 1), position(i, 2)};
          int ix, iy, iz;
          g.cell_coordinates(ri, ix, iy, iz);
          int found = 0;
          for_each_in_neighbor_cells(g, start, members, particle_cell, mask, ix, iy, iz, [&](int j) {
            if (j == i) return;
            const Vec3 d{ri.x - position(j, 0), ri.y - position(j, 1), ri.z - position(j, 2)};
            if (dot(d, d) < radius_sq) {
              if (found < capacity) list(i, found) = j;
              ++found;
            }
          });
          count(i) = found;
          if (found > most_found) most_found = found;
        },
        Kokkos::Max<int>(most));
    if (most <= max_neighbors_) break;
    max_neighbors_ = most + 2;  // grow and rebuild: a dense pack needs more room
  }
  auto reference = reference_position_;
  Kokkos::parallel_for(
      "millfire::neighbors::remember_positions", Kokkos::RangePolicy<ExecSpace>(exec, 0, n), KOKKOS_LAMBDA(int i) {
        for (int d = 0; d < 3; ++d) reference(i, d) = static_cast<float>(position(i, d));
      });
  ++builds_;
}

}  // namespace millfire
