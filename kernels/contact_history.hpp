#pragma once
// The tangential springs of the frictional contacts (kernels/tangential_law.hpp): one
// displacement xi per contact, kept from step to step on the device.
//   grain-grain  one per place of the neighbour list, laid out as the list was when the
//                springs were last written (its starts, counts and partners kept here);
//                after a build the springs follow their pairs into the new rows (matched
//                by partner), and after a renumbering in space order by the permutation
//   grain-wall   per grain: the side wall's, then the base's
//   grain-ball   per grain and ball; with the force and torque each grain put on each
//                ball (the balls' kernel sums them, so a contact is evaluated once)
//   ball-wall, ball-ball  per ball
// A contact that opens has xi = 0. The list holds each pair in both grains' rows, each
// place knowing the other (`other_place`); the place in the row of the grain with the lower
// index owns the pair (its spring, and its evaluation: kernels/pair_results.hpp), and the
// other holds zero: seen from the other grain the spring is the owner's negated. A pair
// listed in one row only is owned there; each row's owned places are listed (`owned`), so
// that the force kernel visits only those. Most places of a row hold no contact; a bit per
// place (the first 64 of each row) marks those whose spring may be non-zero, so the force
// kernel reads and clears only those, not every place of every row at every step.
// Likewise a grain's bits `touching` mark its wall and ball slots that may be non-zero, so
// that a grain touching nothing reads none of them (nor does the balls' sum its shares).
#include <Kokkos_Core.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "grain_policy.hpp"
#include "neighbor_list.hpp"
#include "pair_ownership.hpp"
#include "pair_results.hpp"
#include "table_rows.hpp"
#include "view_bytes.hpp"

namespace millfire {

template <class MemorySpace>
struct ContactHistory {
  using vector_view = Kokkos::View<double* [3], Kokkos::LayoutRight, MemorySpace>;
  using table_view = Kokkos::View<double**, Kokkos::LayoutRight, MemorySpace>;
  using index_view = Kokkos::View<int*, MemorySpace>;

  bool on = false;       // some contact has friction or rolling resistance
  bool rolling = false;  // some contact's rolling resistance is a spring (EPSD): a second spring per slot
  double dt = 0;         // s: the step the springs are stretched over
  vector_view pair;
  vector_view rolling_pair;          // the rolling springs' torques, laid out as `pair` (empty without EPSD)
  index_view start, count, partner;  // the list's layout when `pair` was last written
  // Per place of that layout: the same pair's place in the partner's row (-1: none).
  index_view other_place;
  // Per grain, the places of its row that own their pair: owned_count(i) of them, their
  // offsets in the row at owned(start(i)) on.
  index_view owned, owned_count;
  PairResults<MemorySpace> results;  // the pair pass's output, laid out as the list
  // Per grain: bit k set where place k of its row may hold a non-zero spring (a clear bit
  // means xi = 0); places from 64 on are always read.
  Kokkos::View<std::uint64_t*, MemorySpace> stretched;
  // Per grain: bit 0 (side) and 1 (base) set where the wall spring may be non-zero, bit
  // 2 + b where the spring or the share of ball b may be (balls from 30 on: always read).
  Kokkos::View<std::uint32_t*, MemorySpace> touching;
  // The per-body tables: tangential springs first, then (EPSD) the rolling springs in the
  // same order (wall: side at 6, base at 9; per ball: from 3 balls on).
  table_view wall;              // (grains, 6 or 12)
  table_view ball_particle;     // (grains, 3 or 6 balls)
  table_view ball_share;        // (grains, 6 balls): force xyz, torque xyz on ball b
  table_view ball_dissipation;  // (grains, balls): ball b's half of the contact's dissipation, while accounted
  table_view ball_wall;         // (balls, 6 or 12)
  table_view ball_ball;         // (balls, 3 or 6 balls)

  ContactHistory() = default;
  ContactHistory(int grains, int balls, double time_step, bool rolling_springs = false)
      : on(true), rolling(rolling_springs), dt(time_step), touching("millfire::history::touching", grains),
        wall("millfire::history::wall", grains, rolling_springs ? 12 : 6),
        ball_particle("millfire::history::ball_particle", grains, (rolling_springs ? 6 : 3) * balls),
        ball_share("millfire::history::ball_share", grains, 6 * balls),
        ball_wall("millfire::history::ball_wall", balls, rolling_springs ? 12 : 6),
        ball_ball("millfire::history::ball_ball", balls, (rolling_springs ? 6 : 3) * balls) {}

  // The dissipation accounted (kernels/dissipation.hpp): the tables for the partners' halves,
  // laid out from the next follow() on.
  void account_dissipation(int grains, int balls) {
    results.with_shares = true;
    ball_dissipation = table_view("millfire::history::ball_dissipation", grains, balls);
  }

  // Values per place of the list in pairs_in_row_order: the tangential spring, then the
  // rolling one (EPSD).
  int values_per_place() const { return rolling ? 6 : 3; }

  // Every spring released, laid out as `rows`.
  template <class ExecSpace>
  void clear(const ExecSpace& exec, const NeighborRows<MemorySpace>& rows) {
    for (const table_view* t : {&wall, &ball_particle, &ball_share, &ball_wall, &ball_ball})
      Kokkos::deep_copy(exec, *t, 0.0);
    Kokkos::deep_copy(exec, touching, 0);
    start = index_view();
    follow(exec, rows, index_view());
  }

  // The list was built again over the same grains: each spring moves to its pair's place.
  template <class ExecSpace>
  void follow_rebuild(const ExecSpace& exec, const NeighborRows<MemorySpace>& rows) {
    follow(exec, rows, index_view());
  }
  // The grains were renumbered (new index k holds old grain order(k)) and the list built
  // again: the per-grain tables have been gathered with the bodies (they are fields of the
  // engine's state, core/engine/engine_state.hpp); the pairs' follow.
  template <class ExecSpace>
  void follow_renumbering(const ExecSpace& exec, const NeighborRows<MemorySpace>& rows, const index_view& order) {
    follow(exec, rows, order);
  }
  // The bits `touching` set from the springs (after the tables were written from outside,
  // as by a restart); the shares are rewritten by the next force evaluation.
  template <class ExecSpace>
  void mark_touching(const ExecSpace& exec) const;

  // For a checkpoint: the pair springs in row order (grain by grain, each row in its
  // order), values_per_place() each; every other table as it is.
  std::vector<double> pairs_in_row_order() const;
  // The saved springs back into the places of `rows`, the same rows in the same order.
  template <class ExecSpace>
  void restore_pairs(const ExecSpace& exec, const NeighborRows<MemorySpace>& rows, const std::vector<double>& saved);

  // The memory of the pairs' springs and their layout (the per-body tables, which the
  // engine's state lists, aside).
  std::size_t layout_bytes() const {
    return view_bytes(pair, start, count, partner, other_place, owned, owned_count, stretched, ball_share,
                      ball_dissipation, rolling_pair, spare_pair, spare_rolling_pair, spare_stretched, spare_start,
                      spare_count, spare_partner, spare_other_place, spare_owned, spare_owned_count) +
           results.device_bytes();
  }

  // Part of follow() (public for CUDA's extended lambdas).
  template <class ExecSpace>
  void follow(const ExecSpace& exec, const NeighborRows<MemorySpace>& rows, const index_view& order);

 private:
  // On a GPU, the layout before the last follow() is kept to be written over by the next:
  // a build then allocates nothing unless the list grew (freeing device memory would
  // synchronise the host with the device). On the host the old layout is freed.
  static constexpr bool keeps_spares = !Kokkos::SpaceAccessibility<Kokkos::HostSpace, MemorySpace>::accessible;
  vector_view spare_pair, spare_rolling_pair;
  Kokkos::View<std::uint64_t*, MemorySpace> spare_stretched;
  index_view spare_start, spare_count, spare_partner, spare_other_place, spare_owned, spare_owned_count;
};

namespace detail {
// `spare` if it holds `extent` rows, else a new View of them (uninitialised).
template <class View>
View reused_or_new(View& spare, std::size_t extent, const char* label) {
  if (spare.extent(0) == extent) return spare;
  spare = View();
  return View(Kokkos::view_alloc(Kokkos::WithoutInitializing, std::string(label)), extent);
}
// `next` becomes the current View, the current one the spare.
template <class View>
void replace_keeping_spare(View& current, View& spare, const View& next) {
  spare = current;
  current = next;
}
}  // namespace detail

template <class MemorySpace>
template <class ExecSpace>
void ContactHistory<MemorySpace>::follow(const ExecSpace& exec, const NeighborRows<MemorySpace>& rows,
                                         const index_view& order) {
  const int n = static_cast<int>(rows.count.extent(0));
  const vector_view next = detail::reused_or_new(spare_pair, rows.entries.extent(0), "millfire::history::pair");
  const vector_view next_rolling =
      rolling ? detail::reused_or_new(spare_rolling_pair, rows.entries.extent(0), "millfire::history::rolling_pair")
              : vector_view();
  const auto old_rolling = rolling_pair;
  const bool with_rolling = rolling;
  const auto next_stretched = detail::reused_or_new(spare_stretched, n, "millfire::history::stretched");
  const bool had_layout = static_cast<int>(start.extent(0)) == n + 1;
  const bool had_others = had_layout && other_place.extent(0) == partner.extent(0);
  const auto old_start = start, old_count = count, old_partner = partner, old_other = other_place;
  const auto old = pair;
  const auto old_stretched = stretched;
  const bool renumbered = order.extent(0) > 0;
  const index_view next_other =
      detail::reused_or_new(spare_other_place, rows.entries.extent(0), "millfire::history::other_place");
  const index_view next_owned = detail::reused_or_new(spare_owned, rows.entries.extent(0), "millfire::history::owned");
  const index_view next_owned_count = detail::reused_or_new(spare_owned_count, n, "millfire::history::owned_count");
  Kokkos::deep_copy(exec, next_other, -1);
  // Every place of the new rows written: the spring its pair had (seen from this row's
  // grain) where it owns the pair, else zero; each pair's two places linked by the row of
  // its higher index (which alone writes them).
  Kokkos::parallel_for(
      "millfire::history::follow", light_policy(exec, n), KOKKOS_LAMBDA(int i) {
        const int count_i = rows.count(i), start_i = rows.start(i);
        std::uint64_t now = 0;
        const int was = renumbered ? order(i) : i;
        const int first = had_layout ? old_start(was) : 0, places = had_layout ? old_count(was) : 0;
        const std::uint64_t marks = had_layout ? old_stretched(was) : 0;
        int from = 0;  // rows keep their order mostly: search on from the last match
        int owning = 0;
        for (int k = 0; k < count_i; ++k) {
          const int place = start_i + k;
          const int j = rows.entries(place);
          int other = -1;  // the pair's place in j's row, found (and both linked) by the higher index's row
          if (j < i) {
            // i is listed once in j's row, at no place one could guess: the whole row is
            // compared without a branch (a loop leaving at the match mispredicts once a pair).
            for (int q = rows.start(j), end = q + rows.count(j); q < end; ++q) other = rows.entries(q) == i ? q : other;
            if (other >= 0) {
              next_other(place) = other;
              next_other(other) = place;
            }
          }
          const bool owned = owns_pair(i, j, other);
          if (owned) next_owned(start_i + owning++) = k;
          const int j_was = renumbered ? order(j) : j;
          bool kept = false;
          for (int q = 0; q < places && owned; ++q) {
            const int p = from + q < places ? from + q : from + q - places;  // (from + q) mod places
            if (old_partner(first + p) == j_was) {
              // The old spring: here, or negated at the old owner's place.
              int at = first + p, bit = p;
              std::uint64_t held_marks = marks;
              double sign = 1;
              if (had_others && old_other(at) >= 0 && j_was < was) {
                at = old_other(at);
                bit = at - old_start(j_was);
                held_marks = old_stretched(j_was);
                sign = -1;
              }
              if (bit >= 64 || (held_marks >> bit & 1)) {
                for (int c = 0; c < 3; ++c) next(place, c) = sign * old(at, c);
                if (with_rolling)
                  for (int c = 0; c < 3; ++c) next_rolling(place, c) = sign * old_rolling(at, c);
                if (k < 64) now |= std::uint64_t{1} << k;
                kept = true;
              }
              from = p + 1 < places ? p + 1 : 0;
              break;
            }
          }
          if (!kept) {
            for (int c = 0; c < 3; ++c) next(place, c) = 0;
            if (with_rolling)
              for (int c = 0; c < 3; ++c) next_rolling(place, c) = 0;
          }
        }
        next_stretched(i) = now;
        next_owned_count(i) = owning;
      });
  // The rows' tail past the last count (the list's spare capacity) stays unread.
  detail::replace_keeping_spare(pair, spare_pair, next);
  detail::replace_keeping_spare(rolling_pair, spare_rolling_pair, next_rolling);
  detail::replace_keeping_spare(stretched, spare_stretched, next_stretched);
  // The list's layout, copied into the spare layout's Views.
  const index_view next_start = detail::reused_or_new(spare_start, n + 1, "millfire::history::start");
  const index_view next_count = detail::reused_or_new(spare_count, n, "millfire::history::count");
  const index_view next_partner =
      detail::reused_or_new(spare_partner, rows.entries.extent(0), "millfire::history::partner");
  Kokkos::deep_copy(exec, next_start, rows.start);
  Kokkos::deep_copy(exec, next_count, rows.count);
  Kokkos::deep_copy(exec, next_partner, rows.entries);
  detail::replace_keeping_spare(start, spare_start, next_start);
  detail::replace_keeping_spare(count, spare_count, next_count);
  detail::replace_keeping_spare(partner, spare_partner, next_partner);
  detail::replace_keeping_spare(other_place, spare_other_place, next_other);
  detail::replace_keeping_spare(owned, spare_owned, next_owned);
  detail::replace_keeping_spare(owned_count, spare_owned_count, next_owned_count);
  results.lay_out(exec, rows, other_place, owned_count);
  if constexpr (!keeps_spares) {
    spare_pair = spare_rolling_pair = vector_view();
    spare_stretched = decltype(spare_stretched)();
    spare_start = spare_count = spare_partner = spare_other_place = spare_owned = spare_owned_count = index_view();
  }
}

// The bit of `touching` that marks grain i's spring and share with ball b (0: none, read always).
KOKKOS_INLINE_FUNCTION std::uint32_t ball_touching_bit(int b) { return b < 30 ? std::uint32_t{4} << b : 0; }

template <class MemorySpace>
template <class ExecSpace>
void ContactHistory<MemorySpace>::mark_touching(const ExecSpace& exec) const {
  const auto bits = touching;
  const auto walls = wall;
  const auto balls = ball_particle;
  const int n_balls = static_cast<int>(ball_particle.extent(1)) / (rolling ? 6 : 3);
  const bool with_rolling = rolling;  // the rolling springs: columns 6.. of `walls`, 3 n_balls.. of `balls`
  Kokkos::parallel_for(
      "millfire::history::mark_touching", light_policy(exec, touching.extent(0)), KOKKOS_LAMBDA(int i) {
        auto held = [&](const table_view& t, int first, int second) {
          return detail::row_is_nonzero(t, i, first) || (with_rolling && detail::row_is_nonzero(t, i, second));
        };
        std::uint32_t marked = (held(walls, 0, 6) ? 1u : 0u) | (held(walls, 3, 9) ? 2u : 0u);
        for (int b = 0; b < n_balls; ++b)
          if (held(balls, 3 * b, 3 * n_balls + 3 * b)) marked |= ball_touching_bit(b);
        bits(i) = marked;
      });
}

template <class MemorySpace>
std::vector<double> ContactHistory<MemorySpace>::pairs_in_row_order() const {
  const auto s = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), start);
  const auto c = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), count);
  const auto xi = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), pair);
  const auto m = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), rolling_pair);
  std::vector<double> out;
  for (size_t i = 0; i < c.extent(0); ++i)
    for (int k = 0; k < c(i); ++k) {
      for (int d = 0; d < 3; ++d) out.push_back(xi(s(i) + k, d));
      if (rolling)
        for (int d = 0; d < 3; ++d) out.push_back(m(s(i) + k, d));
    }
  return out;
}

template <class MemorySpace>
template <class ExecSpace>
void ContactHistory<MemorySpace>::restore_pairs(const ExecSpace& exec, const NeighborRows<MemorySpace>& rows,
                                                const std::vector<double>& saved) {
  follow(exec, rows, index_view());
  const auto s = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), rows.start);
  const auto c = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), rows.count);
  auto xi = Kokkos::create_mirror_view(pair);
  auto m = Kokkos::create_mirror_view(rolling_pair);
  Kokkos::deep_copy(xi, 0.0);
  Kokkos::deep_copy(m, 0.0);
  const auto other = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), other_place);
  const auto partners = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), rows.entries);
  const size_t per_place = values_per_place();
  size_t at = 0;
  auto mismatch = [] { return std::invalid_argument("restore: the saved contact springs do not match the list"); };
  for (size_t i = 0; i < c.extent(0); ++i)
    for (int k = 0; k < c(i); ++k) {
      if (at + per_place > saved.size()) throw mismatch();
      const int j = partners(s(i) + k);
      const bool owned = owns_pair(static_cast<int>(i), j, other(s(i) + k));  // the other place holds zero
      for (int d = 0; d < 3; ++d, ++at) xi(s(i) + k, d) = owned ? saved[at] : 0.0;
      if (rolling)
        for (int d = 0; d < 3; ++d, ++at) m(s(i) + k, d) = owned ? saved[at] : 0.0;
    }
  if (at != saved.size()) throw mismatch();
  auto marks = Kokkos::create_mirror_view(stretched);
  for (size_t i = 0; i < c.extent(0); ++i) {
    marks(i) = 0;
    for (int k = 0; k < c(i) && k < 64; ++k)
      if (detail::row_is_nonzero(xi, s(i) + k, 0) || (rolling && detail::row_is_nonzero(m, s(i) + k, 0)))
        marks(i) |= std::uint64_t{1} << k;
  }
  Kokkos::deep_copy(exec, pair, xi);
  Kokkos::deep_copy(exec, rolling_pair, m);
  Kokkos::deep_copy(exec, stretched, marks);
}

}  // namespace millfire
