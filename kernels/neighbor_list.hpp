#pragma once
// Verlet neighbour list of the powder, built through the cell grid. It holds every pair
// closer than list_radius = interaction_radius + skin at build time, so that until some
// pair's separation has changed by the skin it contains every pair closer than
// interaction_radius: the contact set (and the ignition set, within d_ig) equals the
// brute-force set at every step. The rebuild test bounds that change by the two largest
// displacements relative to the powder's common drift (kernels/displacement_bound.hpp);
// when that bound fails because a few grains escaped, their own pairs are checked and the
// list kept if they are all listed (kernels/escaped_grains.hpp).
// Neighbours are stored in cell-traversal order, which is the same on every backend.
#include <Kokkos_Core.hpp>
#include <stdexcept>
#include <string>

#include "cell_grid.hpp"
#include "displacement_bound.hpp"
#include "escaped_grains.hpp"
#include "grain_policy.hpp"
#include "neighbor_list_state.hpp"
#include "neighbor_row_fill.hpp"
#include "spatial_order.hpp"

namespace millfire {

// The list as the kernels read it: grain i's count(i) neighbours are entries(start(i)) on.
// Rows are as long as each grain's need at the last build plus room, so the list's memory
// follows the mean need, not the largest; they are laid out in grain order, except those
// that outgrew their places at a build, which lie after the last row (rows never overlap).
template <class MemorySpace>
struct NeighborRows {
  Kokkos::View<int*, MemorySpace> start, count, entries;
  KOKKOS_INLINE_FUNCTION int size(int i) const { return count(i); }
  KOKKOS_INLINE_FUNCTION int operator()(int i, int k) const { return entries(start(i) + k); }
};

// Thrown by the rebuild test when a grain's position is NaN or infinite.
struct NonFinitePositions : std::runtime_error {
  using std::runtime_error::runtime_error;
};

template <class MemorySpace>
class NeighborList {
 public:
  using index_view = Kokkos::View<int*, MemorySpace>;
  using position_view = Kokkos::View<double* [3], Kokkos::LayoutRight, MemorySpace>;
  // Positions at the last build, in single precision: the rebuild test compares a
  // displacement with skin/2 (~50 um), far above float's resolution on a vial (~10 nm).
  using reference_view = Kokkos::View<float* [3], Kokkos::LayoutRight, MemorySpace>;

  NeighborList() = default;
  NeighborList(GridShape shape, double interaction_radius, double skin)
      : grid_(shape), interaction_radius_(interaction_radius), skin_(skin),
        overflowed_count_("millfire::neighbors::overflowed_count") {}

  // Rebuilds the list if some pair's separation may have changed by the skin since the
  // last build. Returns true when it rebuilt.
  template <class ExecSpace>
  bool update(const ExecSpace& exec, const position_view& position) {
    if (static_cast<int>(count_.extent(0)) != static_cast<int>(position.extent(0))) {
      build(exec, position);
      return true;
    }
    return rebuild_if_moved(exec, position, measure_displacements(exec, position, drift_, escape_sq()));
  }

  template <class ExecSpace>
  void build(const ExecSpace& exec, const position_view& position);
  // Part of build() (public only because CUDA's extended lambdas cannot live in a private
  // member): moves the `recorded` rows that overflowed the pass just made, below.
  template <class ExecSpace>
  bool rows_moved_to_spare(const ExecSpace& exec, int total, int recorded);

  // The rebuild test when the caller has measured the displacements through watch(), as
  // the step's kick-drift kernel does. A failed test is measured again against the
  // bound's own centre before the list is rebuilt (one reduction, far cheaper than a build).
  template <class ExecSpace>
  bool rebuild_if_moved(const ExecSpace& exec, const position_view& position, const DisplacementBound& bound) {
    if (bound.non_finite > 0)
      throw NonFinitePositions(std::to_string(bound.non_finite) +
                               " grain(s) reached a NaN or infinite position: the run diverged (a time step too "
                               "large for the contact stiffness, or overlapping bodies at the start)");
    // The test first, while the marks are the kick's: the drift below may measure again.
    const bool exact = still_exact(exec, position, bound, drift_);
    // When every grain escaped (a jump, not a step), the centre of all of them.
    drift_ =
        bound.any_stayed() ? bound.centre(drift_) : measure_displacements(exec, position, drift_, 1e300).centre(drift_);
    if (exact) return false;
    const DisplacementBound centred = measure_displacements(exec, position, drift_, escape_sq());
    if (still_exact(exec, position, centred, drift_)) return false;
    build(exec, position);
    return true;
  }

  // Displacements since the last build, against the common shift `shift`, with the grains
  // beyond sqrt(escape_sq) marked escaped (the caller passes the bound to rebuild_if_moved).
  template <class ExecSpace>
  DisplacementBound measure_displacements(const ExecSpace& exec, const position_view& position, Vec3 shift,
                                          double escape_sq) const {
    DisplacementWatch<MemorySpace> w = watch(shift);
    w.escape_sq = escape_sq;
    DisplacementBound bound;
    Kokkos::parallel_reduce(
        "millfire::neighbors::displacement", light_policy(exec, position.extent(0)),
        KOKKOS_LAMBDA(int i, DisplacementBound& b) {
          w.add(b, i, {position(i, 0), position(i, 1), position(i, 2)});
        },
        DisplacementBoundReducer(bound));
    return bound;
  }

  // What a kernel needs to measure the displacements against `shift` (by default the
  // drift the next test expects) and mark the escaped grains.
  DisplacementWatch<MemorySpace> watch(Vec3 shift) const { return {reference_position_, shift, escape_sq(), escaped_}; }
  DisplacementWatch<MemorySpace> watch() const { return watch(drift_); }

  // Grains farther than this from the drift have escaped: half the allowed change, m^2.
  double escape_sq() const {
    const double escape = 0.5 * allowed_separation_change();
    return escape * escape;
  }

  // The common shift the next displacement measurement should use (zero after a build).
  Vec3 drift() const { return drift_; }

  NeighborRows<MemorySpace> rows() const { return {start_, count_, entries_}; }
  std::size_t capacity() const { return entries_.extent(0); }  // places in all rows

  // The grains were renumbered (new index k holds old grain order(k), or the ordering's
  // last order): the rows' sizes for the next build follow them. The list itself is
  // rebuilt by the caller.
  template <class ExecSpace>
  void follow_renumbering(const ExecSpace& exec, const index_view& order) {
    gather_rows(exec, order, count_);
  }
  template <class ExecSpace>
  void follow_renumbering(const ExecSpace& exec, SpaceOrdering<MemorySpace>& ordering) {
    ordering.gather(exec, count_);
  }
  double list_radius() const { return interaction_radius_ + skin_; }
  int builds() const { return builds_; }
  // Rows moved to the spare places, searched again alone, since construction.
  long rows_moved() const { return rows_moved_; }
  // Rebuild tests that failed on the displacements but kept the list because every pair
  // of the escaped grains was listed, since construction.
  long kept_by_escape_check() const { return kept_by_escape_check_; }
  const CellGrid<MemorySpace>& grid() const { return grid_; }
  std::size_t device_bytes() const {
    return view_bytes(start_, count_, entries_, reference_position_, built_from_, escaped_, overflowed_,
                      overflowed_count_) +
           grid_.device_bytes();
  }

  // For a checkpoint: the positions of the last build and the rebuild test's state.
  NeighborListState saved_state() const {
    NeighborListState s;
    auto from = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), built_from_);
    s.built_from.assign(from.data(), from.data() + from.span());
    auto marks = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), escaped_);
    s.escaped.assign(marks.data(), marks.data() + marks.span());
    s.drift[0] = drift_.x, s.drift[1] = drift_.y, s.drift[2] = drift_.z;
    s.builds = builds_;
    s.escapes_checked = escapes_checked_, s.rows_moved = rows_moved_, s.kept_by_escape_check = kept_by_escape_check_;
    return s;
  }
  // The list of a saved state: built again from the same positions in the same order, it
  // holds the same rows in the same order (only where they lie may differ), so the forces
  // and the rebuild tests that follow are the ones the saved run had.
  template <class ExecSpace>
  void restore(const ExecSpace& exec, const NeighborListState& s) {
    const size_t n = s.built_from.size() / 3;
    if (s.built_from.size() != 3 * n || s.escaped.size() != n)
      throw std::invalid_argument("neighbour list: the saved state's arrays do not match");
    position_view from(Kokkos::view_alloc(Kokkos::WithoutInitializing, "millfire::neighbors::saved_positions"), n);
    auto host = Kokkos::create_mirror_view(from);
    std::copy(s.built_from.begin(), s.built_from.end(), host.data());
    Kokkos::deep_copy(exec, from, host);
    build(exec, from);
    auto marks = Kokkos::create_mirror_view(escaped_);
    std::copy(s.escaped.begin(), s.escaped.end(), marks.data());
    Kokkos::deep_copy(exec, escaped_, marks);
    exec.fence();
    drift_ = Vec3{s.drift[0], s.drift[1], s.drift[2]};
    builds_ = s.builds;
    escapes_checked_ = s.escapes_checked, rows_moved_ = s.rows_moved, kept_by_escape_check_ = s.kept_by_escape_check;
  }

  // Rebuild when two displacements (against the drift) add up to the skin, less 1 um for
  // each: the float reference positions are exact to ~3e-8 m inside a 1 m vial, so no pair
  // can slip inside the interaction radius unseen.
  double allowed_separation_change() const {
    const double allowed = skin_ - 2e-6;
    return allowed > 0 ? allowed : 0.0;
  }

 private:
  // Whether `bound` (measured against `shift`) proves the list still exact: by e_1 + e_2,
  // else by checking the pairs of the grains it marked escaped.
  template <class ExecSpace>
  bool still_exact(const ExecSpace& exec, const position_view& position, const DisplacementBound& bound, Vec3 shift) {
    bool exact = bound.largest_pair_separation_change() <= allowed_separation_change();
    if (!exact && can_check_escapes(bound)) {
      exact = escaped_pairs_listed(exec, grid_.search(), rows(), position, escaped_, shift, interaction_radius_);
      escapes_checked_ += bound.escaped;
      if (exact) ++kept_by_escape_check_;
    }
    return exact;
  }
  // The escapes can be checked when they are at most a quarter of the grains (more, and the
  // powder as a whole is spreading: the rebuild is near anyway), no grain moved so far from
  // the drift that the build's cells could miss one of its pairs, and the escapes checked
  // since the build, these included, are fewer than the grains: a build searches the cells
  // once per grain, so checking never costs much more than rebuilding would have. (A check
  // also reads every grain's mark, a byte against the build's search of dozens of slots.)
  bool can_check_escapes(const DisplacementBound& b) const {
    const long grains = static_cast<long>(count_.extent(0));
    const double reach = grid_.shape().cell_size - interaction_radius_ - 2e-6;
    return b.escaped <= grains / 4 + 32 && std::sqrt(b.first_sq) <= reach && escapes_checked_ + b.escaped <= grains;
  }

  CellGrid<MemorySpace> grid_;
  double interaction_radius_ = 0, skin_ = 0;
  bool counted_ = false;  // count_ holds the need of a build (else rows start at 17 places)
  int builds_ = 0;
  long escapes_checked_ = 0;  // escaped grains checked since the last build
  Vec3 drift_;
  index_view start_, count_, entries_;
  reference_view reference_position_;
  position_view built_from_;                           // the positions of the last build (for a checkpoint)
  Kokkos::View<unsigned char*, MemorySpace> escaped_;  // marks of the last measurement
  index_view overflowed_;                              // grains whose row overflowed in the last pass
  Kokkos::View<int, MemorySpace> overflowed_count_;
  long rows_moved_ = 0;
  long kept_by_escape_check_ = 0;
};

template <class MemorySpace>
template <class ExecSpace>
void NeighborList<MemorySpace>::build(const ExecSpace& exec, const position_view& position) {
  const int n = static_cast<int>(position.extent(0));
  grid_.rebuild(exec, position);
  if (static_cast<int>(start_.extent(0)) != n + 1) {
    count_ = index_view("millfire::neighbors::count", n);
    start_ = index_view("millfire::neighbors::start", n + 1);
    reference_position_ = reference_view("millfire::neighbors::reference_position", n);
    built_from_ = position_view("millfire::neighbors::built_from", n);
    escaped_ = Kokkos::View<unsigned char*, MemorySpace>("millfire::neighbors::escaped", n);
    overflowed_ = index_view("millfire::neighbors::overflowed", n / 8 + 32);
    counted_ = false;
  }
  // A kernel on exec, not a deep_copy: Kokkos 3.4 copies between host Views on its default
  // host space (all the OpenMP threads) whatever space it is given, and a build on one
  // thread (engine/thread_governor.hpp) would wait for the team.
  auto built_from = built_from_;
  Kokkos::parallel_for(
      "millfire::neighbors::built_from", light_policy(exec, n), KOKKOS_LAMBDA(int i) {
        for (int d = 0; d < 3; ++d) built_from(i, d) = position(i, d);
      });
  const double radius_sq = list_radius() * list_radius();
  const CellSearch<MemorySpace> cells = grid_.search();
  auto start = start_;
  auto count = count_;
  auto reference = reference_position_;
  auto overflowed = overflowed_;
  auto overflowed_count = overflowed_count_;
  const int overflow_record = static_cast<int>(overflowed_.extent(0));
  for (;;) {
    // Row i: the last build's need plus an eighth and 2 (17 places before any build), so
    // that a grain gaining a neighbour or two between builds still fits.
    const bool counted = counted_;
    Kokkos::parallel_scan(
        "millfire::neighbors::row_starts", light_policy(exec, n + 1),
        KOKKOS_LAMBDA(int i, int& running, bool final_pass) {
          if (final_pass) start(i) = running;
          if (i < n) {
            const int need = counted ? count(i) : 14;
            running += need + need / 8 + 2;
          }
        });
    int total = 0;
    Kokkos::deep_copy(exec, total, Kokkos::subview(start_, n));
    exec.fence();
    // The allocation follows the need both ways: it grows when the rows do not fit, and
    // shrinks when they fill less than two thirds of it (a powder that spread out), so the
    // memory tracks the state rather than its worst moment. It keeps an eighth to spare
    // (a quarter when it grows), where the rows that overflow are moved (below).
    const int allocated = static_cast<int>(entries_.extent(0));
    if (allocated < total || 3 * total < 2 * allocated)
      entries_ = index_view(Kokkos::view_alloc(Kokkos::WithoutInitializing, "millfire::neighbors::entries"),
                            allocated < total ? total + total / 4 : total + total / 8);
    auto entries = entries_;
    Kokkos::deep_copy(exec, overflowed_count_, 0);
    // Over the grid's slots rather than the particle index: consecutive work items are
    // neighbours in space and read the same runs of slots.
    Kokkos::parallel_for(
        "millfire::neighbors::build", grain_policy(exec, n), KOKKOS_LAMBDA(int a) MILLFIRE_INLINED_BODY {
          const int i = cells.slot_particle(a);
          const Vec3 ri{cells.slot_position(a, 0), cells.slot_position(a, 1), cells.slot_position(a, 2)};
          const int first = start(i), capacity = start(i + 1) - first;
          const int found = fill_row(cells, i, ri, radius_sq, entries, first, capacity);
          count(i) = found;
          if (found + 1 > capacity) {
            const int k = Kokkos::atomic_fetch_add(&overflowed_count(), 1);
            if (k < overflow_record) overflowed(k) = i;
          }
          reference(i, 0) = static_cast<float>(ri.x);
          reference(i, 1) = static_cast<float>(ri.y);
          reference(i, 2) = static_cast<float>(ri.z);
        });
    int overflowing = 0;  // rows too short, recorded or not
    Kokkos::deep_copy(exec, overflowing, overflowed_count_);
    exec.fence();
    counted_ = true;  // count now holds every grain's need, overflowing or not
    // A pass on the first guess is always followed by one on the counts just found, so
    // that the rows fit the state from the first build on (a gas needs a few places, not 16).
    if (!counted) continue;
    if (overflowing == 0 || rows_moved_to_spare(exec, total, overflowing)) break;
  }
  drift_ = Vec3{};
  escapes_checked_ = 0;
  ++builds_;
}

// A gas of thousands of grains has some grain gaining neighbours at nearly every build, and
// one short row would cost a second search of every grain. The rows that overflowed move instead to the allocation's
// spare places after the last row, sized to their need just found, and only they are searched again. Each row's content
// and order are what a full pass gives (the same slot positions, the same traversal), so nothing downstream changes;
// only where a row lies. The next build lays every row out again from the counts. False (a full pass is needed) when
// the record or the spare places are too small.
template <class MemorySpace>
template <class ExecSpace>
bool NeighborList<MemorySpace>::rows_moved_to_spare(const ExecSpace& exec, int total, int recorded) {
  if (recorded > static_cast<int>(overflowed_.extent(0))) return false;
  auto start = start_;
  auto count = count_;
  auto overflowed = overflowed_;
  int moved_places = 0;
  Kokkos::parallel_scan(
      "millfire::neighbors::spare_rows", light_policy(exec, recorded),
      KOKKOS_LAMBDA(int k, int& running, bool final_pass) {
        const int i = overflowed(k);
        if (final_pass) start(i) = total + running;
        running += count(i) + 1;
      },
      moved_places);
  if (total + moved_places > static_cast<int>(entries_.extent(0))) return false;  // starts are laid out again
  const double radius_sq = list_radius() * list_radius();
  const CellSearch<MemorySpace> cells = grid_.search();
  auto entries = entries_;
  auto reference = reference_position_;
  Kokkos::parallel_for(
      "millfire::neighbors::search_moved_rows", light_policy(exec, recorded), KOKKOS_LAMBDA(int k) {
        const int i = overflowed(k);
        const Vec3 ri{reference(i, 0), reference(i, 1), reference(i, 2)};  // its slot position
        fill_row(cells, i, ri, radius_sq, entries, start(i), count(i) + 1);
      });
  rows_moved_ += recorded;
  return true;
}

}  // namespace millfire
