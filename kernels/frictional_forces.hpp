#pragma once
// The contact forces and torques when some contact has friction or rolling resistance
// (kernels/frictional_contact.hpp), with the tangential springs of kernels/contact_history.hpp:
// each body's contacts in the order of kernels/contact_traversal.hpp, each body summing its
// own force and torque in a fixed order. Every contact is evaluated once: a grain-grain
// contact by the place of the list that owns it (the owned rows), which leaves the
// partner's result (the same force negated) for a second pass to add
// (kernels/pair_results.hpp); a grain-ball contact by the grain, which leaves the ball's
// share for the balls' kernel to sum in fixed chunks.
#include <Kokkos_Core.hpp>

#include "contact_forces.hpp"
#include "contact_history.hpp"
#include "contact_traversal.hpp"
#include "flag_dispatch.hpp"
#include "frictional_contact.hpp"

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
// 1/|d| and m* from one division, as in sphere_pair_force. The linear law's contact, the hot
// loop of a frictional run, is inlined always; Hertz's is left to the compiler (which
// inlines it or not: with -march=native, a different choice rounds the fused multiply-adds
// differently).
template <LawSet Laws>
KOKKOS_FORCEINLINE_FUNCTION FrictionalForce sphere_contact(const ContactLaws& laws, PairType type, Vec3 d,
                                                           double dist_sq, double m1, double a1, Vec3 v1, Vec3 w1,
                                                           double inertia_1, double m2, double a2, Vec3 v2, Vec3 w2,
                                                           Vec3& xi, Vec3& rolling, double dt, bool advance,
                                                           ContactDissipation& dissipated) {
  const double reach = a1 + a2;
  const double dist = kmath::sqrt(dist_sq), total = m1 + m2;
  const double q = 1.0 / (total * dist);
  const ContactKinematics c{(total * q) * d, v1 - v2, a1 * w1 + a2 * w2, w1 - w2, inertia_1, sphere_inertia(m2, a2)};
  const SphereContactShape effective_radius{a1, a2, reach};
  if constexpr (Laws == LawSet::linear)
    return frictional_contact_inlined<Laws>(laws, type, m1 * m2 * dist * q, reach - dist, c, effective_radius, xi,
                                            rolling, dt, advance, dissipated);
  else
    return frictional_contact<Laws>(laws, type, m1 * m2 * dist * q, reach - dist, c, effective_radius, xi, rolling, dt,
                                    advance, dissipated);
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

// One body's motion and its force and torque so far.
struct FrictionalBody {
  Vec3 v, w;
  double a, m, inertia;
  Vec3 f, torque;
  KOKKOS_FORCEINLINE_FUNCTION void add(const FrictionalForce& out) {
    f = f + out.force;
    torque = torque + out.rolling_torque - a * out.n_cross_ft;
  }
};

// One wall contact of a body with its springs in row i of `springs` (marked by `bit` in
// `touching`): out of contact they are released, in contact read, stretched and stored;
// its dissipation into `dissipated` (kernels/dissipation.hpp).
template <LawSet Laws, class Springs, class EffectiveRadius>
KOKKOS_FORCEINLINE_FUNCTION void frictional_wall_contact(const ContactLaws& laws, PairType type, const WallContact& c,
                                                         const EffectiveRadius& effective_radius, FrictionalBody& body,
                                                         const Springs& springs, int i, SpringSlots slots,
                                                         std::uint32_t bit, TouchingBits& touching, double dt,
                                                         bool advance, ContactDissipation& dissipated) {
  const bool held = touching.held(bit);
  if (c.overlap <= 0) {
    if (held && advance) slots.release(springs, i);
    if (held && !advance) touching.after |= bit;  // a force evaluation outside a step keeps the springs
    return;
  }
  Vec3 xi, rolling;
  slots.read(springs, i, held, xi, rolling);
  const ContactKinematics k{c.normal, body.v, body.a * body.w, body.w, body.inertia, 0.0};
  const FrictionalForce out = frictional_contact<Laws>(laws, type, body.m, c.overlap, k, effective_radius, xi, rolling,
                                                       dt, advance, dissipated);
  const bool stretched = nonzero(xi) || nonzero(rolling);
  if (advance && (held || stretched)) slots.store(springs, i, xi, rolling);
  if (advance ? stretched : held) touching.after |= bit;
  body.add(out);
}

// The springs a body keeps for the vial: (i, 0..2) side, 3..5 base, the rolling ones at
// 6..11; bits 1 and 2 of `touching`.
KOKKOS_FORCEINLINE_FUNCTION SpringSlots wall_slots(WallPart part, bool rolling_springs) {
  return part == WallPart::side ? SpringSlots{0, rolling_springs ? 6 : -1} : SpringSlots{3, rolling_springs ? 9 : -1};
}
KOKKOS_FORCEINLINE_FUNCTION std::uint32_t wall_bit(WallPart part) { return part == WallPart::side ? 1u : 2u; }

// What a grain's frictional contacts read and write of the history (the Views alone, so
// that the force kernel captures no more than it uses).
template <class MemorySpace>
struct GrainSprings {
  using History = ContactHistory<MemorySpace>;
  typename History::vector_view pair, rolling_pair;
  typename History::index_view owned, owned_count, slot, in_reach;
  decltype(PairResults<MemorySpace>::value) value;
  decltype(PairResults<MemorySpace>::share) share;
  decltype(PairResults<MemorySpace>::reach_marks) reach_marks;
  decltype(History::stretched) stretched;
  decltype(History::touching) touching;
  typename History::table_view wall, ball_particle, ball_share, ball_dissipation;
  double dt;
  bool rolling;
  explicit GrainSprings(const History& h)
      : pair(h.pair), rolling_pair(h.rolling_pair), owned(h.owned), owned_count(h.owned_count), slot(h.results.slot),
        in_reach(h.results.in_reach), value(h.results.value), share(h.results.share),
        reach_marks(h.results.reach_marks), stretched(h.stretched), touching(h.touching), wall(h.wall),
        ball_particle(h.ball_particle), ball_share(h.ball_share), ball_dissipation(h.ball_dissipation), dt(h.dt),
        rolling(h.rolling) {}
};

// What a ball's frictional contacts read and write of the history.
template <class MemorySpace>
struct BallSprings {
  using History = ContactHistory<MemorySpace>;
  typename History::table_view wall, ball_ball;
  double dt;
  bool rolling;
  explicit BallSprings(const History& h) : wall(h.ball_wall), ball_ball(h.ball_ball), dt(h.dt), rolling(h.rolling) {}
};

// Grain i's own contacts: its walls, the grain-grain contacts it owns (each pair's
// partner's result left in the partner's slot), its balls.
template <LawSet Laws, class MemorySpace>
struct GrainFrictionalContacts {
  const ContactLaws& laws;
  const BodyViews<MemorySpace>& powder;
  const BodyViews<MemorySpace>& balls;
  const GrainSprings<MemorySpace>& springs;
  int i;
  bool advance;
  FrictionalBody body;
  TouchingBits touching;
  std::uint64_t marks, reached;          // the row's places with a spring, in reach, as left before
  std::uint64_t now = 0, reach_now = 0;  // the same, as this evaluation leaves them
  DissipationShares dissipated;  // the grain's shares (the partners' halves left in their slots), the frictional parts
  bool touched_ball = false;     // whether it touches a ball (its stress event)

  template <class EffectiveRadius>
  KOKKOS_FORCEINLINE_FUNCTION void wall(WallPart part, const WallContact& c, const EffectiveRadius& effective_radius) {
    ContactDissipation e = dissipated.contact();
    frictional_wall_contact<Laws>(laws, PairType::particle_vial, c, effective_radius, body, springs.wall, i,
                                  wall_slots(part, springs.rolling), wall_bit(part), touching, springs.dt, advance, e);
    dissipated.add_evaluated(GrainPartner::vial, e);
  }
  KOKKOS_FORCEINLINE_FUNCTION void grain_apart(int, const SpherePair&, RowPlace at) {
    const bool marked = at.k >= 64 || (marks >> at.k & 1);
    const bool was_in_reach = at.k >= 64 || (reached >> at.k & 1);  // from place 64 on: unknown
    if (advance && marked) {
      store_at(springs.pair, at.place, 0, Vec3{});
      if (springs.rolling) store_at(springs.rolling_pair, at.place, 0, Vec3{});
    }
    if (was_in_reach) {
      const int s = springs.slot(at.place);
      if (s >= 0) springs.in_reach(s) = 0;
    }
  }
  KOKKOS_FORCEINLINE_FUNCTION void grain(int j, const SpherePair& p, RowPlace at) {
    const int k = at.k, place = at.place;
    const bool marked = k >= 64 || (marks >> k & 1);
    Vec3 xi = marked ? row(springs.pair, place) : Vec3{};
    Vec3 rolling = marked && springs.rolling ? row(springs.rolling_pair, place) : Vec3{};
    const double aj = powder.radius(j);
    ContactDissipation e = dissipated.contact();
    const FrictionalForce out = sphere_contact<Laws>(
        laws, PairType::particle_particle, p.d, p.dist_sq, body.m, body.a, body.v, body.w, body.inertia, powder.mass(j),
        aj, row(powder.velocity, j), row(powder.spin, j), xi, rolling, springs.dt, advance, e);
    body.add(out);
    dissipated.add_evaluated(GrainPartner::grain, e);
    const int s = springs.slot(place);
    if (s >= 0) {  // on j: the force negated, the rolling torque negated, -a_j n x F_t; j's half
      store_at(springs.value, s, 0, -out.force);
      store_at(springs.value, s, 3, -out.rolling_torque - aj * out.n_cross_ft);
      if (dissipated.on) springs.share(s) = 0.5 * e.total();
      if (k >= 64 || !(reached >> k & 1)) springs.in_reach(s) = 1;
    }
    if (k < 64) reach_now |= std::uint64_t{1} << k;
    const bool holds = nonzero(xi) || nonzero(rolling);
    if (advance && (marked || holds)) {
      store_at(springs.pair, place, 0, xi);
      if (springs.rolling) store_at(springs.rolling_pair, place, 0, rolling);
    }
    if (k < 64 && holds) now |= std::uint64_t{1} << k;
  }
  KOKKOS_FORCEINLINE_FUNCTION SpringSlots ball_slots(int b) const {
    return {3 * b, springs.rolling ? 3 * balls.size() + 3 * b : -1};
  }
  // Whether the grain may have touched a ball at the evaluation before: a ball's bit held
  // (each ball touched sets it), or a ball past the bits' thirty.
  KOKKOS_FORCEINLINE_FUNCTION bool touched_ball_before() const {
    return (touching.before & ~(wall_bit(WallPart::side) | wall_bit(WallPart::base))) != 0 || balls.size() > 30;
  }
  KOKKOS_FORCEINLINE_FUNCTION void ball(int b, const SpherePair& p) {
    if (p.touching())
      ball_touching(b, p);
    else
      ball_apart(b);
  }
  KOKKOS_FORCEINLINE_FUNCTION void ball_touching(int b, const SpherePair& p) {
    const std::uint32_t bit = ball_touching_bit(b);
    const SpringSlots slots = ball_slots(b);
    Vec3 xi, rolling;
    slots.read(springs.ball_particle, i, touching.held(bit), xi, rolling);
    ContactDissipation e = dissipated.contact();
    const FrictionalForce out =
        sphere_contact<Laws>(laws, laws.for_ball<Laws>(PairType::ball_particle, b), p.d, p.dist_sq, body.m, body.a,
                             body.v, body.w, body.inertia, balls.mass(b), balls.radius(b), row(balls.velocity, b),
                             row(balls.spin, b), xi, rolling, springs.dt, advance, e);
    body.add(out);
    dissipated.add_evaluated(GrainPartner::ball, e);
    if (dissipated.on) springs.ball_dissipation(i, b) = 0.5 * e.total();  // the ball's half, for its sum
    if (advance) slots.store(springs.ball_particle, i, xi, rolling);
    store_at(springs.ball_share, i, 6 * b, -out.force);
    store_at(springs.ball_share, i, 6 * b + 3, -out.rolling_torque - balls.radius(b) * out.n_cross_ft);
    touching.after |= bit;
    touched_ball = true;
  }
  KOKKOS_FORCEINLINE_FUNCTION void ball_apart(int b) {
    const std::uint32_t bit = ball_touching_bit(b);
    if (dissipated.on && bit == 0) springs.ball_dissipation(i, b) = 0;  // a ball whose sum reads every grain
    if (!touching.held(bit)) return;
    const SpringSlots slots = ball_slots(b);
    if (advance) {
      slots.release(springs.ball_particle, i);
    } else {
      Vec3 xi, rolling;
      slots.read(springs.ball_particle, i, true, xi, rolling);
      if (nonzero(xi) || nonzero(rolling)) touching.after |= bit;
    }
    release_at(springs.ball_share, i, 6 * b);
    release_at(springs.ball_share, i, 6 * b + 3);
  }
};

// Ball b's own contacts: its walls and the other balls (every slot read).
template <LawSet Laws, class MemorySpace>
struct BallFrictionalContacts {
  const ContactLaws& laws;
  const BodyViews<MemorySpace>& balls;
  const BallSprings<MemorySpace>& springs;
  int b;
  PairType wall_type;
  bool advance;
  FrictionalBody body;
  TouchingBits every_slot;
  DissipationShares dissipated;
  double frictional[2] = {0, 0};  // the tangential and rolling part of the vial and ball shares

  KOKKOS_FORCEINLINE_FUNCTION void add_frictional_half(BallFrictionalPartner partner, const ContactDissipation& e) {
    if (dissipated.on) frictional[static_cast<int>(partner)] += 0.5 * (e.tangential + e.rolling);
  }
  template <class EffectiveRadius>
  KOKKOS_FORCEINLINE_FUNCTION void wall(WallPart part, const WallContact& c, const EffectiveRadius& effective_radius) {
    ContactDissipation e = dissipated.contact();
    frictional_wall_contact<Laws>(laws, wall_type, c, effective_radius, body, springs.wall, b,
                                  wall_slots(part, springs.rolling), wall_bit(part), every_slot, springs.dt, advance,
                                  e);
    dissipated.add_half(BallPartner::vial, e);
    add_frictional_half(BallFrictionalPartner::vial, e);
  }
  KOKKOS_FORCEINLINE_FUNCTION SpringSlots ball_slots(int o) const {
    return {3 * o, springs.rolling ? 3 * balls.size() + 3 * o : -1};
  }
  KOKKOS_FORCEINLINE_FUNCTION void ball(int o, const SpherePair& p) {
    if (!p.touching()) {
      if (advance) ball_slots(o).release(springs.ball_ball, b);
      return;
    }
    const SpringSlots slots = ball_slots(o);
    Vec3 xi, rolling;
    slots.read(springs.ball_ball, b, true, xi, rolling);
    ContactDissipation e = dissipated.contact();
    const FrictionalForce out = sphere_contact<Laws>(
        laws, laws.for_balls<Laws>(b, o), p.d, p.dist_sq, body.m, body.a, body.v, body.w, body.inertia, balls.mass(o),
        balls.radius(o), row(balls.velocity, o), row(balls.spin, o), xi, rolling, springs.dt, advance, e);
    body.add(out);
    dissipated.add_half(BallPartner::ball, e);
    add_frictional_half(BallFrictionalPartner::ball, e);
    if (advance) slots.store(springs.ball_ball, b, xi, rolling);
  }
};

// What a grain's accounted evaluation adds to the tallies once its contacts are summed:
// its stress event followed, its shares and frictional parts added.
template <bool Accounts, class MemorySpace>
struct GrainTallies {
  DissipationTable<MemorySpace> shares, frictional;
  StressEvents<MemorySpace> stress;
  double dt;
  explicit GrainTallies(const DissipationTally<MemorySpace>& t)
      : shares(t.powder), frictional(t.powder_frictional), stress(t.stress), dt(t.dt) {}
  KOKKOS_FORCEINLINE_FUNCTION DissipationShares start() const { return {true, dt}; }
  template <class Contacts>
  KOKKOS_FORCEINLINE_FUNCTION void add(int i, const Contacts& c) const {
    // A grain that touches no ball and touched none before has no event to open or close:
    // its event state is not read.
    if (c.touched_ball || c.touched_ball_before()) stress.follow(i, c.touched_ball, shares);
    c.dissipated.add_to(shares, i);
    c.dissipated.add_frictional_to(frictional, i);
  }
};
// An evaluation that accounts nothing holds none of it.
template <class MemorySpace>
struct GrainTallies<false, MemorySpace> {
  explicit GrainTallies(const DissipationTally<MemorySpace>&) {}
  KOKKOS_FORCEINLINE_FUNCTION DissipationShares start() const { return {}; }
  template <class Contacts>
  KOKKOS_FORCEINLINE_FUNCTION void add(int, const Contacts&) const {}
};
}  // namespace detail

// Each grain's own contacts, its force and torque written. Springs stretched and stored
// with `advance`. `Accounts` (advance with the tally on) compiles the dissipation's and the
// stress events' bookkeeping in (detail::GrainTallies); without it the kernel holds none
// of it.
template <LawSet Laws, bool Accounts, class ExecSpace, class MemorySpace>
void frictional_powder_forces(const ExecSpace& exec, const SystemState<MemorySpace>& state,
                              const NeighborList<MemorySpace>& neighbors, const ContactModel& model,
                              const ContactHistory<MemorySpace>& history, bool advance,
                              const DissipationTally<MemorySpace>& tally) {
  const auto powder = state.powder;
  const auto balls = state.balls;
  const auto list = neighbors.rows();
  const detail::GrainSprings<MemorySpace> springs(history);
  const detail::GrainTallies<Accounts, MemorySpace> tallies(tally);
  Kokkos::parallel_for(
      "millfire::forces::frictional_powder", grain_policy(exec, powder.size()), KOKKOS_LAMBDA(int i) {
        using namespace detail;
        const double ai = powder.radius(i), mi = powder.mass(i);
        GrainFrictionalContacts<Laws, MemorySpace> contacts{
            model.laws,
            powder,
            balls,
            springs,
            i,
            advance,
            FrictionalBody{row(powder.velocity, i), row(powder.spin, i), ai, mi, sphere_inertia(mi, ai), {}, {}},
            TouchingBits{springs.touching(i), 0},
            springs.stretched(i),
            springs.reach_marks(i),
            0,
            0,
            tallies.start()};
        visit_owned_grain_contacts(model.vial, powder, balls, list, springs.owned, springs.owned_count, i, contacts);
        if (advance) springs.stretched(i) = contacts.now;
        springs.reach_marks(i) = contacts.reach_now;
        springs.touching(i) = contacts.touching.after;
        store_at(powder.force, i, 0, contacts.body.f);
        store_at(powder.torque, i, 0, contacts.body.torque);
        tallies.add(i, contacts);
      });
}

// The grain-grain contacts that other grains own, added to each grain's force and torque
// from its slots, in row order; with `accounting` and the tally on, their dissipation's
// halves to the grain's shares.
template <class ExecSpace, class MemorySpace>
void add_partner_contacts(const ExecSpace& exec, const SystemState<MemorySpace>& state,
                          const ContactHistory<MemorySpace>& history, const DissipationTally<MemorySpace>& tally = {},
                          bool accounting = false) {
  const auto powder = state.powder;
  const auto results = history.results;
  const auto dissipated = tally.powder;
  const bool shares = accounting && tally.on();
  Kokkos::parallel_for(
      "millfire::forces::frictional_partner_contacts", grain_policy(exec, powder.size()),
      KOKKOS_LAMBDA(int i) MILLFIRE_INLINED_BODY {
        results.add_to(powder, i);
        if (shares) results.add_shares_to(dissipated, i);
      });
}

template <LawSet Laws, class ExecSpace, class MemorySpace>
void frictional_ball_forces(const ExecSpace& exec, const SystemState<MemorySpace>& state, const ContactModel& model,
                            const ContactHistory<MemorySpace>& history, const BallReductionBuffer<MemorySpace>& buffer,
                            bool advance, const DissipationTally<MemorySpace>& tally) {
  const auto powder = state.powder;
  const auto balls = state.balls;
  const auto partial = buffer.partial;
  const auto share = history.ball_share;
  const auto ball_dissipation = history.ball_dissipation;
  const auto touching_of = history.touching;
  const auto dissipated = tally.balls;
  const auto frictional = tally.balls_frictional;
  const DissipationShares no_shares = tally.shares(advance);
  const int n_powder = powder.size(), n_balls = balls.size();
  const int chunks = static_cast<int>(partial.extent(0));
  const int chunk = buffer.chunk;
  const auto grains_touching = tally.grains_touching;
  const detail::BallSprings<MemorySpace> springs(history);
  if (n_balls == 0) return;
  // The grains' shares in fixed chunks, in grain order: only those of grains touching the
  // ball (the others' are zero). In a step the touching bits are this evaluation's: the
  // grains counted as touching the ball are those whose bit is set (past the bits' thirty
  // balls, those that overlap it).
  Kokkos::parallel_for(
      "millfire::forces::frictional_ball_powder_chunks", light_policy(exec, chunks), KOKKOS_LAMBDA(int c) {
        const int end = kmath::min(n_powder, (c + 1) * chunk);
        for (int b = 0; b < n_balls; ++b) {
          const std::uint32_t bit = ball_touching_bit(b);
          double sum[6] = {0, 0, 0, 0, 0, 0}, dissipation = 0;
          int touching = 0;
          for (int i = c * chunk; i < end; ++i)
            if (bit == 0 || (touching_of(i) & bit) != 0) {
              for (int q = 0; q < 6; ++q) sum[q] += share(i, 6 * b + q);
              if (no_shares.on) {
                dissipation += ball_dissipation(i, b);
                if (bit != 0 || sphere_pair(detail::row(powder.position, i), powder.radius(i), balls, b).touching())
                  ++touching;
              }
            }
          for (int q = 0; q < 6; ++q) partial(c, b, q) = sum[q];
          if (no_shares.on) buffer.store_grain_part(c, b, dissipation, touching);
        }
      });
  Kokkos::parallel_for(
      "millfire::forces::frictional_balls", light_policy(exec, n_balls), KOKKOS_LAMBDA(int b) {
        using namespace detail;
        const double ab = balls.radius(b), mb = balls.mass(b);
        BallFrictionalContacts<Laws, MemorySpace> contacts{
            model.laws,
            balls,
            springs,
            b,
            model.laws.for_ball<Laws>(PairType::ball_vial, b),
            advance,
            FrictionalBody{row(balls.velocity, b), row(balls.spin, b), ab, mb, sphere_inertia(mb, ab), {}, {}},
            {},
            no_shares};
        visit_ball_contacts(model.vial, balls, b, contacts);
        Vec3 f = contacts.body.f, torque = contacts.body.torque;
        for (int c = 0; c < chunks; ++c) {
          f = f + Vec3{partial(c, b, 0), partial(c, b, 1), partial(c, b, 2)};
          torque = torque + Vec3{partial(c, b, 3), partial(c, b, 4), partial(c, b, 5)};
        }
        if (contacts.dissipated.on)
          grains_touching(b) =
              buffer.add_grain_parts(b, contacts.dissipated.share[static_cast<int>(BallPartner::grain)]);
        contacts.dissipated.add_to(dissipated, b);
        if (contacts.dissipated.on)
          for (int p = 0; p < 2; ++p) frictional(b, p) += contacts.frictional[p];
        store_at(balls.force, b, 0, f);
        store_at(balls.torque, b, 0, torque);
      });
}

// Whether the force evaluation adds the partners' results to the grains (`added`), or
// leaves them to the next step's first pass over the grains (kernels/fused_step.hpp).
enum class PartnerContacts { added, left_to_next_kick };

// Forces and torques on every body, the springs stretched over the step (advance) or only
// read (hold: a force evaluation outside a step, as after placement or a restart).
// With `advance` and the tally on, each body's shares of its contacts' dissipation are
// added to it (the partners' halves of the grain pairs with the partners' contacts).
template <class ExecSpace, class MemorySpace>
void compute_frictional_forces(const ExecSpace& exec, const SystemState<MemorySpace>& state,
                               const NeighborList<MemorySpace>& neighbors, const ContactModel& model,
                               const ContactHistory<MemorySpace>& history,
                               const BallReductionBuffer<MemorySpace>& buffer, HistoryUpdate update,
                               PartnerContacts partners = PartnerContacts::added,
                               const DissipationTally<MemorySpace>& tally = {}) {
  const bool advance = update == HistoryUpdate::advance;
  with_flag(advance && tally.on(), [&](auto accounts) {
    if (model.laws.all_linear())
      frictional_powder_forces<LawSet::linear, accounts>(exec, state, neighbors, model, history, advance, tally);
    else
      frictional_powder_forces<LawSet::any, accounts>(exec, state, neighbors, model, history, advance, tally);
  });
  if (model.laws.all_linear())
    frictional_ball_forces<LawSet::linear>(exec, state, model, history, buffer, advance, tally);
  else
    frictional_ball_forces<LawSet::any>(exec, state, model, history, buffer, advance, tally);
  if (partners == PartnerContacts::added) add_partner_contacts(exec, state, history, tally, advance);
}

}  // namespace millfire
