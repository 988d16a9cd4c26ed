#pragma once
// The contact forces and torques when some contact has friction or rolling resistance
// (kernels/tangential_law.hpp), with the tangential springs of kernels/contact_history.hpp:
// the contacts of kernels/contact_forces.hpp, each body summing its own force and torque in
// a fixed order. Every contact is evaluated once: a grain-grain contact by the place of the
// list that owns it, which leaves the partner's result (the same force negated) for a
// second pass to add (kernels/pair_results.hpp); a grain-ball contact by the grain, which
// leaves the ball's share for the balls' kernel to sum in fixed chunks.
#include <Kokkos_Core.hpp>

#include "contact_forces.hpp"
#include "contact_history.hpp"
#include "tangential_law.hpp"

namespace millfire {

// Whether a force evaluation stretches and stores the springs (a step) or only reads them.
enum class HistoryUpdate { advance, hold };

namespace detail {
KOKKOS_FORCEINLINE_FUNCTION bool nonzero(Vec3 x) { return x.x != 0 || x.y != 0 || x.z != 0; }
// Stores zero where the slot is not zero already (most are: a read costs less than a write).
template <class V>
KOKKOS_FORCEINLINE_FUNCTION void release_at(const V& v, int i, int first) {
  if (row_is_nonzero(v, i, first)) store_at(v, i, first, Vec3{});
}

// Sphere 1 (mass m1, radius a1, velocity v1, spin w1, inertia I1) on sphere 2 at
// separation d = r1 - r2, in contact (|d|^2 = dist_sq < (a1 + a2)^2), with its spring xi:
// 1/|d| and m* from one division, as in sphere_pair_force.
template <LawSet Laws>
KOKKOS_FORCEINLINE_FUNCTION FrictionalForce sphere_contact(const ContactLaws& laws, PairType type, Vec3 d,
                                                           double dist_sq, double m1, double a1, Vec3 v1, Vec3 w1,
                                                           double inertia_1, double m2, double a2, Vec3 v2, Vec3 w2,
                                                           Vec3& xi, Vec3& rolling, double dt, bool advance) {
  const double reach = a1 + a2;
  const double dist = kmath::sqrt(dist_sq), total = m1 + m2;
  const double q = 1.0 / (total * dist);
  const ContactKinematics c{(total * q) * d, v1 - v2, a1 * w1 + a2 * w2, w1 - w2, inertia_1, sphere_inertia(m2, a2)};
  return frictional_contact<Laws>(
      laws, type, m1 * m2 * dist * q, reach - dist, c, [=] { return a1 * a2 / reach; }, xi, rolling, dt, advance);
}

// The slots of a grain's springs that may hold a non-zero value (ContactHistory::touching):
// `before` as the last evaluation left them, `after` as this one leaves them.
struct TouchingBits {
  std::uint32_t before = ~std::uint32_t{0};  // all set: every slot read (the balls' walls)
  std::uint32_t after = 0;
  // Bit 0 (read always) or a slot's bit set before.
  KOKKOS_FORCEINLINE_FUNCTION bool held(std::uint32_t bit) const { return bit == 0 || (before & bit) != 0; }
};

// A contact's two springs in a per-body table: the tangential one at column `slot`, the
// rolling one (EPSD) at `rolling_slot` (< 0: none kept).
struct SpringSlots {
  int slot, rolling_slot;
  template <class Springs>
  KOKKOS_FORCEINLINE_FUNCTION void read(const Springs& springs, int i, bool held, Vec3& xi, Vec3& rolling) const {
    xi = held ? row_at(springs, i, slot) : Vec3{};
    rolling = held && rolling_slot >= 0 ? row_at(springs, i, rolling_slot) : Vec3{};
  }
  template <class Springs>
  KOKKOS_FORCEINLINE_FUNCTION void store(const Springs& springs, int i, Vec3 xi, Vec3 rolling) const {
    store_at(springs, i, slot, xi);
    if (rolling_slot >= 0) store_at(springs, i, rolling_slot, rolling);
  }
  template <class Springs>
  KOKKOS_FORCEINLINE_FUNCTION void release(const Springs& springs, int i) const {
    release_at(springs, i, slot);
    if (rolling_slot >= 0) release_at(springs, i, rolling_slot);
  }
};

// One wall contact of a sphere (mass m, radius a, inertia I, velocity v, spin w) with its
// springs in row i of `springs` (marked by `bit` in `touching`): out of contact they are
// released, in contact read, stretched and stored. Adds to f and torque.
template <LawSet Laws, class Springs, class EffectiveRadius>
KOKKOS_FORCEINLINE_FUNCTION void frictional_wall_contact(const ContactLaws& laws, PairType type, const WallContact& c,
                                                         const EffectiveRadius& effective_radius, double m, double a,
                                                         double inertia, Vec3 v, Vec3 w, const Springs& springs, int i,
                                                         SpringSlots slots, std::uint32_t bit, TouchingBits& touching,
                                                         double dt, bool advance, Vec3& f, Vec3& torque) {
  const bool held = touching.held(bit);
  if (c.overlap <= 0) {
    if (held && advance) slots.release(springs, i);
    if (held && !advance) touching.after |= bit;  // a force evaluation outside a step keeps the springs
    return;
  }
  Vec3 xi, rolling;
  slots.read(springs, i, held, xi, rolling);
  const ContactKinematics k{c.normal, v, a * w, w, inertia, 0.0};
  const FrictionalForce out =
      frictional_contact<Laws>(laws, type, m, c.overlap, k, effective_radius, xi, rolling, dt, advance);
  const bool stretched = nonzero(xi) || nonzero(rolling);
  if (advance && (held || stretched)) slots.store(springs, i, xi, rolling);
  if (advance ? stretched : held) touching.after |= bit;
  f = f + out.force;
  torque = torque + out.rolling_torque - a * out.n_cross_ft;
}

// A sphere against the vial's side and base, with the springs in `springs` (i, 0..2 side,
// 3..5 base, the rolling ones at 6..11; bits 1 and 2 of `touching`).
template <LawSet Laws, class Springs>
KOKKOS_FORCEINLINE_FUNCTION void frictional_wall_contacts(const ContactModel& model, PairType type, double m, double a,
                                                          Vec3 r, Vec3 v, Vec3 w, const Springs& springs, int i,
                                                          bool rolling_springs, TouchingBits& touching, double dt,
                                                          bool advance, Vec3& f, Vec3& torque) {
  const double inertia = sphere_inertia(m, a);
  WallContact side;  // clear of the side: no contact
  if (!clear_of_side(model.vial, r, a)) side = side_contact(model.vial, r, a);
  const double vial_radius = model.vial.radius;
  frictional_wall_contact<Laws>(
      model.laws, type, side, [=] { return side_wall_radius(a, vial_radius); }, m, a, inertia, v, w, springs, i,
      SpringSlots{0, rolling_springs ? 6 : -1}, 1u, touching, dt, advance, f, torque);
  frictional_wall_contact<Laws>(
      model.laws, type, base_contact(model.vial, r, a), [=] { return a; }, m, a, inertia, v, w, springs, i,
      SpringSlots{3, rolling_springs ? 9 : -1}, 2u, touching, dt, advance, f, torque);
}

// Sphere 1's contact with sphere 2 (at separation d = r1 - r2, |d|^2 = dist_sq), with the
// springs xi and rolling held for it (zero where none is): out of reach, returns false and touches
// nothing; in reach, adds the force and torque on sphere 1 to f and torque and returns true
// with `out`, xi stretched over the step (advance).
template <LawSet Laws>
KOKKOS_FORCEINLINE_FUNCTION bool sphere_contact_on(const ContactLaws& laws, PairType type, Vec3 d, double m1, double a1,
                                                   Vec3 v1, Vec3 w1, double inertia_1, double m2, double a2, Vec3 v2,
                                                   Vec3 w2, Vec3& xi, Vec3& rolling, double dt, bool advance,
                                                   FrictionalForce& out, Vec3& f, Vec3& torque) {
  const double dist_sq = dot(d, d), reach = a1 + a2;
  if (dist_sq >= reach * reach) return false;
  out =
      sphere_contact<Laws>(laws, type, d, dist_sq, m1, a1, v1, w1, inertia_1, m2, a2, v2, w2, xi, rolling, dt, advance);
  f = f + out.force;
  torque = torque + out.rolling_torque - a1 * out.n_cross_ft;
  return true;
}
}  // namespace detail

// Each grain's own contacts: its walls, the grain-grain contacts it owns (each pair's
// partner's result left in the partner's slot), its balls; the force and torque written.
// Springs stretched and stored with `advance`.
template <LawSet Laws, class ExecSpace, class MemorySpace>
void frictional_powder_forces(const ExecSpace& exec, const SystemState<MemorySpace>& state,
                              const NeighborList<MemorySpace>& neighbors, const ContactModel& model,
                              const ContactHistory<MemorySpace>& history, bool advance) {
  const auto powder = state.powder;
  const auto balls = state.balls;
  const auto list = neighbors.rows();
  const auto owned = history.owned;
  const auto owned_count = history.owned_count;
  const auto pair = history.pair;
  const auto rolling_pair = history.rolling_pair;
  const auto stretched = history.stretched;
  const auto slot_of = history.results.slot;
  const auto value = history.results.value;
  const auto in_reach = history.results.in_reach;
  const auto reach_marks = history.results.reach_marks;
  const auto touching_of = history.touching;
  const auto wall = history.wall;
  const auto ball_springs = history.ball_particle;
  const auto share = history.ball_share;
  const double dt = history.dt;
  const bool rolling_springs = history.rolling;
  const int n_balls = balls.size();
  Kokkos::parallel_for(
      "millfire::forces::frictional_powder", grain_policy(exec, powder.size()), KOKKOS_LAMBDA(int i) {
        using namespace detail;
        const Vec3 ri = row(powder.position, i), vi = row(powder.velocity, i), wi = row(powder.spin, i);
        const double ai = powder.radius(i), mi = powder.mass(i), inertia_i = sphere_inertia(mi, ai);
        Vec3 f, torque;
        TouchingBits touching;
        touching.before = touching_of(i);
        frictional_wall_contacts<Laws>(model, PairType::particle_vial, mi, ai, ri, vi, wi, wall, i, rolling_springs,
                                       touching, dt, advance, f, torque);
        const int first = list.start(i);
        const std::uint64_t marks = stretched(i), reached = reach_marks(i);
        std::uint64_t now = 0, reach_now = 0;
        for (int q = 0, owning = owned_count(i); q < owning; ++q) {
          const int k = owned(first + q), place = first + k, j = list(i, k);
          const bool marked = k >= 64 || (marks >> k & 1);
          const bool was_in_reach = k >= 64 || (reached >> k & 1);  // from place 64 on: unknown
          const Vec3 d = ri - row(powder.position, j);
          const double dist_sq = dot(d, d), aj = powder.radius(j), reach = ai + aj;
          if (dist_sq >= reach * reach) {
            if (advance && marked) {
              store_at(pair, place, 0, Vec3{});
              if (rolling_springs) store_at(rolling_pair, place, 0, Vec3{});
            }
            if (was_in_reach) {
              const int s = slot_of(place);
              if (s >= 0) in_reach(s) = 0;
            }
            continue;
          }
          Vec3 xi = marked ? row(pair, place) : Vec3{};
          Vec3 rolling = marked && rolling_springs ? row(rolling_pair, place) : Vec3{};
          const FrictionalForce out = sphere_contact<Laws>(
              model.laws, PairType::particle_particle, d, dist_sq, mi, ai, vi, wi, inertia_i, powder.mass(j), aj,
              row(powder.velocity, j), row(powder.spin, j), xi, rolling, dt, advance);
          f = f + out.force;
          torque = torque + out.rolling_torque - ai * out.n_cross_ft;
          const int s = slot_of(place);
          if (s >= 0) {  // on j: the force negated, the rolling torque negated, -a_j n x F_t
            store_at(value, s, 0, -out.force);
            store_at(value, s, 3, -out.rolling_torque - aj * out.n_cross_ft);
            if (k >= 64 || !(reached >> k & 1)) in_reach(s) = 1;
          }
          if (k < 64) reach_now |= std::uint64_t{1} << k;
          const bool holds = nonzero(xi) || nonzero(rolling);
          if (advance && (marked || holds)) {
            store_at(pair, place, 0, xi);
            if (rolling_springs) store_at(rolling_pair, place, 0, rolling);
          }
          if (k < 64 && holds) now |= std::uint64_t{1} << k;
        }
        if (advance) stretched(i) = now;
        reach_marks(i) = reach_now;
        for (int b = 0; b < n_balls; ++b) {
          const std::uint32_t bit = ball_touching_bit(b);
          const bool held = touching.held(bit);
          const SpringSlots slots{3 * b, rolling_springs ? 3 * n_balls + 3 * b : -1};
          Vec3 xi, rolling;
          slots.read(ball_springs, i, held, xi, rolling);
          FrictionalForce out;
          if (!sphere_contact_on<Laws>(model.laws, model.laws.for_ball<Laws>(PairType::ball_particle, b),
                                       ri - row(balls.position, b), mi, ai, vi, wi, inertia_i, balls.mass(b),
                                       balls.radius(b), row(balls.velocity, b), row(balls.spin, b), xi, rolling, dt,
                                       advance, out, f, torque)) {
            if (!held) continue;
            if (advance) slots.release(ball_springs, i);
            if (!advance && (nonzero(xi) || nonzero(rolling))) touching.after |= bit;
            release_at(share, i, 6 * b);
            release_at(share, i, 6 * b + 3);
            continue;
          }
          if (advance) slots.store(ball_springs, i, xi, rolling);
          store_at(share, i, 6 * b, -out.force);
          store_at(share, i, 6 * b + 3, -out.rolling_torque - balls.radius(b) * out.n_cross_ft);
          touching.after |= bit;
        }
        touching_of(i) = touching.after;
        store_at(powder.force, i, 0, f);
        store_at(powder.torque, i, 0, torque);
      });
}

// The grain-grain contacts that other grains own, added to each grain's force and torque
// from its slots, in row order.
template <class ExecSpace, class MemorySpace>
void add_partner_contacts(const ExecSpace& exec, const SystemState<MemorySpace>& state,
                          const ContactHistory<MemorySpace>& history) {
  const auto powder = state.powder;
  const auto results = history.results;
  Kokkos::parallel_for(
      "millfire::forces::frictional_partner_contacts", grain_policy(exec, powder.size()),
      KOKKOS_LAMBDA(int i) { results.add_to(powder, i); });
}

template <LawSet Laws, class ExecSpace, class MemorySpace>
void frictional_ball_forces(const ExecSpace& exec, const SystemState<MemorySpace>& state, const ContactModel& model,
                            const ContactHistory<MemorySpace>& history, const BallReductionBuffer<MemorySpace>& buffer,
                            bool advance) {
  const auto powder = state.powder;
  const auto balls = state.balls;
  const auto partial = buffer.partial;
  const auto share = history.ball_share;
  const auto touching_of = history.touching;
  const auto wall = history.ball_wall;
  const auto ball_springs = history.ball_ball;
  const double dt = history.dt;
  const bool rolling_springs = history.rolling;
  const int n_powder = powder.size(), n_balls = balls.size();
  const int chunks = static_cast<int>(partial.extent(0));
  const int chunk = buffer.chunk;
  if (n_balls == 0) return;
  // The grains' shares in fixed chunks, in grain order: only those of grains touching the
  // ball (the others' are zero).
  Kokkos::parallel_for(
      "millfire::forces::frictional_ball_powder_chunks", light_policy(exec, chunks), KOKKOS_LAMBDA(int c) {
        const int end = kmath::min(n_powder, (c + 1) * chunk);
        for (int b = 0; b < n_balls; ++b) {
          const std::uint32_t bit = ball_touching_bit(b);
          double sum[6] = {0, 0, 0, 0, 0, 0};
          for (int i = c * chunk; i < end; ++i)
            if (bit == 0 || (touching_of(i) & bit) != 0)
              for (int q = 0; q < 6; ++q) sum[q] += share(i, 6 * b + q);
          for (int q = 0; q < 6; ++q) partial(c, b, q) = sum[q];
        }
      });
  Kokkos::parallel_for(
      "millfire::forces::frictional_balls", light_policy(exec, n_balls), KOKKOS_LAMBDA(int b) {
        using namespace detail;
        const Vec3 rb = row(balls.position, b), vb = row(balls.velocity, b), wb = row(balls.spin, b);
        const double ab = balls.radius(b), mb = balls.mass(b), inertia_b = sphere_inertia(mb, ab);
        Vec3 f, torque;
        TouchingBits every_slot;
        const PairType wall_law = model.laws.for_ball<Laws>(PairType::ball_vial, b);
        frictional_wall_contacts<Laws>(model, wall_law, mb, ab, rb, vb, wb, wall, b, rolling_springs, every_slot, dt,
                                       advance, f, torque);
        for (int o = 0; o < n_balls; ++o) {
          if (o == b) continue;
          const SpringSlots slots{3 * o, rolling_springs ? 3 * n_balls + 3 * o : -1};
          Vec3 xi, rolling;
          slots.read(ball_springs, b, true, xi, rolling);
          FrictionalForce out;
          const bool in_contact =
              sphere_contact_on<Laws>(model.laws, model.laws.for_balls<Laws>(b, o), rb - row(balls.position, o), mb, ab,
                                      vb, wb, inertia_b, balls.mass(o), balls.radius(o), row(balls.velocity, o),
                                      row(balls.spin, o), xi, rolling, dt, advance, out, f, torque);
          if (!advance) continue;
          if (in_contact)
            slots.store(ball_springs, b, xi, rolling);
          else
            slots.release(ball_springs, b);
        }
        for (int c = 0; c < chunks; ++c) {
          f = f + Vec3{partial(c, b, 0), partial(c, b, 1), partial(c, b, 2)};
          torque = torque + Vec3{partial(c, b, 3), partial(c, b, 4), partial(c, b, 5)};
        }
        store_at(balls.force, b, 0, f);
        store_at(balls.torque, b, 0, torque);
      });
}

// Whether the force evaluation adds the partners' results to the grains (`added`), or
// leaves them to the next step's first pass over the grains (kernels/fused_step.hpp).
enum class PartnerContacts { added, left_to_next_kick };

// Forces and torques on every body, the springs stretched over the step (advance) or only
// read (hold: a force evaluation outside a step, as after placement or a restart).
template <class ExecSpace, class MemorySpace>
void compute_frictional_forces(const ExecSpace& exec, const SystemState<MemorySpace>& state,
                               const NeighborList<MemorySpace>& neighbors, const ContactModel& model,
                               const ContactHistory<MemorySpace>& history,
                               const BallReductionBuffer<MemorySpace>& buffer, HistoryUpdate update,
                               PartnerContacts partners = PartnerContacts::added) {
  const bool advance = update == HistoryUpdate::advance;
  if (model.laws.all_linear()) {
    frictional_powder_forces<LawSet::linear>(exec, state, neighbors, model, history, advance);
    frictional_ball_forces<LawSet::linear>(exec, state, model, history, buffer, advance);
  } else {
    frictional_powder_forces<LawSet::any>(exec, state, neighbors, model, history, advance);
    frictional_ball_forces<LawSet::any>(exec, state, model, history, buffer, advance);
  }
  if (partners == PartnerContacts::added) add_partner_contacts(exec, state, history);
}

}  // namespace millfire
