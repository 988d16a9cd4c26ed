#pragma once
// The energy the contacts dissipate (docs/model.md section 4, "Dissipation"), computed in
// the force kernels from each contact's own forces and displacements, never as the residual
// of a balance:
//   normal      (F_n - F_elastic) dd/dt dt: the dashpot's g dd^2 dt, or, while the clamp
//               holds the force at zero, the spring's energy F_elastic (-dd) dt that leaves
//               with it; the cohesion is conservative
//   tangential  -F_t . v_t dt - (E_t' - E_t), E_t = k_t |xi|^2 / 2: the work the bodies
//               lose to the contact less what its spring stores (the dashpot's, and the
//               slider's where the spring is shortened to Coulomb's limit)
//   rolling     -M . w_rel dt, less the EPSD spring's stored |M_k|^2 / (2 k_r) where it has one
// at the force evaluation of each step (the step's positions, its half-step velocities).
// Each contact's energy goes half to each of its two bodies (a wall's half to the vial): a
// grain's share is its mechanical dose. The per-body sums are gathered, each body adding
// its own contacts in the traversal's order (kernels/contact_traversal.hpp): no atomics, the
// same bits on every backend.
#include <Kokkos_Core.hpp>
#include <vector>

#include "grain_policy.hpp"
#include "stress_events.hpp"

namespace millfire {

// The partner a body's share was dissipated with: the columns of DissipationTally's tables.
// A grain's: another grain, the vial, a ball; a ball's: the vial, another ball, a grain.
enum class GrainPartner : int { grain = 0, vial = 1, ball = 2 };
enum class BallPartner : int { vial = 0, ball = 1, grain = 2 };
inline constexpr int dissipation_partners = 3;

// What one contact dissipates in a step, J, by mechanism: filled by the contact laws when
// `on` (a contact evaluated without accounting leaves it at zero and costs nothing more).
struct ContactDissipation {
  bool on = false;
  double dt = 0;
  double normal = 0, tangential = 0, rolling = 0;
  KOKKOS_FORCEINLINE_FUNCTION void add_normal_power(double power) {
    if (on) normal += power * dt;
  }
  KOKKOS_FORCEINLINE_FUNCTION double total() const { return normal + tangential + rolling; }
};

// One body's shares of its contacts' dissipation in a step, by partner, summed in the
// order the kernel visits them; for a grain with friction also the frictional part
// (tangential and rolling) of the contacts it evaluates, whole (DissipationTally's
// powder_frictional).
struct DissipationShares {
  bool on = false;
  double dt = 0;
  double share[dissipation_partners] = {0, 0, 0};
  double frictional[dissipation_partners] = {0, 0, 0};
  KOKKOS_FORCEINLINE_FUNCTION ContactDissipation contact() const { return {on, dt}; }
  template <class Partner>
  KOKKOS_FORCEINLINE_FUNCTION void add_half(Partner partner, const ContactDissipation& c) {
    if (on) share[static_cast<int>(partner)] += 0.5 * c.total();
  }
  // The contact's half, and its whole frictional part (a contact only this body evaluates).
  KOKKOS_FORCEINLINE_FUNCTION void add_evaluated(GrainPartner partner, const ContactDissipation& c) {
    if (!on) return;
    share[static_cast<int>(partner)] += 0.5 * c.total();
    frictional[static_cast<int>(partner)] += c.tangential + c.rolling;
  }
  // Adds the shares to row k of `table` (untouched where every share is zero).
  template <class Table>
  KOKKOS_FORCEINLINE_FUNCTION void add_to(const Table& table, int k) const {
    add_row(table, k, share);
  }
  template <class Table>
  KOKKOS_FORCEINLINE_FUNCTION void add_frictional_to(const Table& table, int k) const {
    add_row(table, k, frictional);
  }

 private:
  template <class Table>
  KOKKOS_FORCEINLINE_FUNCTION void add_row(const Table& table, int k, const double (&row)[dissipation_partners]) const {
    if (!on || (row[0] == 0 && row[1] == 0 && row[2] == 0)) return;
    for (int p = 0; p < dissipation_partners; ++p) table(k, p) += row[p];
  }
};

// A table of bodies' shares by partner (DissipationTally's).
template <class MemorySpace>
using DissipationTable = Kokkos::View<double* [dissipation_partners], Kokkos::LayoutRight, MemorySpace>;

// The energy each body's contacts dissipated since the accounting began, its shares by
// partner, J: per grain and per ball. Off (empty tables) while nobody asks for it, and
// then the force kernels compute exactly what they compute without it.
// The frictional part (tangential and rolling) of each ball's shares with the vial and with
// the other balls, J: the columns of BallFrictionalTable.
enum class BallFrictionalPartner : int { vial = 0, ball = 1 };
template <class MemorySpace>
using BallFrictionalTable = Kokkos::View<double* [2], Kokkos::LayoutRight, MemorySpace>;

// The chunks the totals are summed in (dissipation_totals).
inline constexpr int dissipation_chunk = 512;
inline int dissipation_chunks(int rows) { return (rows + dissipation_chunk - 1) / dissipation_chunk; }

template <class MemorySpace>
struct DissipationTally {
  using table_view = DissipationTable<MemorySpace>;
  table_view powder, balls;
  // The frictional part (tangential and rolling) of the contacts each grain evaluates, whole
  // (with friction a grain-grain contact is its owner's: kernels/contact_history.hpp), by
  // partner: summed over the grains, the frictional part of each pair type's dissipation
  // with grains. Zero without friction.
  table_view powder_frictional;
  BallFrictionalTable<MemorySpace> balls_frictional;  // part of `balls`' vial and ball columns
  table_view partial;                // the totals' chunk sums (scratch, allocated once: not per sample)
  StressEvents<MemorySpace> stress;  // the grains' stress events (kernels/stress_events.hpp)
  // Per ball, the grains touching it at the step's evaluation: the ball kernels count them
  // with its shares, the impact recorder reads them (kernels/ball_impacts.hpp).
  Kokkos::View<int*, MemorySpace> grains_touching;
  double dt = 0;

  DissipationTally() = default;
  DissipationTally(int grains, int n_balls, double dt_)
      : powder("millfire::dissipation::powder", grains), balls("millfire::dissipation::balls", n_balls),
        powder_frictional("millfire::dissipation::powder_frictional", grains),
        balls_frictional("millfire::dissipation::balls_frictional", n_balls),
        partial("millfire::dissipation::partial", dissipation_chunks(grains > n_balls ? grains : n_balls)),
        stress(grains), grains_touching("millfire::dissipation::grains_touching", n_balls), dt(dt_) {}
  bool on() const { return dt > 0; }
  // The shares a kernel sums for one body in a step (`accounting`: a step's evaluation).
  KOKKOS_INLINE_FUNCTION DissipationShares shares(bool accounting) const { return {accounting && dt > 0, dt}; }
};

// Every body's dissipated energy summed, J: the grains' shares by partner, the balls'.
// Summed in fixed chunks of grains and then over the chunks in order, so the totals are
// the same on every backend and thread count.
struct DissipationTotals {
  double grains[dissipation_partners] = {0, 0, 0};
  double balls[dissipation_partners] = {0, 0, 0};
  // The frictional parts: of the grains' evaluated contacts (whole), of the balls' vial and
  // ball shares.
  double grains_frictional[dissipation_partners] = {0, 0, 0};
  double balls_frictional[2] = {0, 0};
};

// The columns of `table` summed into `out` (as many as it has). `partial`: at least as many
// rows as `table` has chunks.
template <class ExecSpace, class Table, class Partial>
void sum_in_chunks(const ExecSpace& exec, const Table& table, const Partial& partial, double* out) {
  constexpr int chunk = dissipation_chunk;
  const int rows = static_cast<int>(table.extent(0)), chunks = dissipation_chunks(rows);
  const int columns = static_cast<int>(table.extent(1));
  for (int p = 0; p < columns; ++p) out[p] = 0;
  if (chunks == 0) return;
  Kokkos::parallel_for(
      "millfire::dissipation::chunks", light_policy(exec, chunks), KOKKOS_LAMBDA(int c) {
        const int end = c * chunk + chunk < rows ? c * chunk + chunk : rows;
        for (int p = 0; p < columns; ++p) {
          double sum = 0;
          for (int k = c * chunk; k < end; ++k) sum += table(k, p);
          partial(c, p) = sum;
        }
      });
  const auto host = Kokkos::create_mirror_view_and_copy(
      Kokkos::HostSpace(), Kokkos::subview(partial, Kokkos::make_pair(0, chunks), Kokkos::ALL()));
  for (int c = 0; c < chunks; ++c)
    for (int p = 0; p < columns; ++p) out[p] += host(c, p);
}

// The grain of the largest dose (its shares summed) and the dose; of two alike, the lower
// index. -1 without grains or accounting, or where the largest dose is below `named_from`
// (then one reduction, not two: the dose start asks only whether a grain has reached the
// critical dose). Exact in any order: the same on every backend.
struct MostDosed {
  int index = -1;
  double dose = 0;
};
template <class ExecSpace, class MemorySpace>
MostDosed most_dosed(const ExecSpace& exec, const DissipationTally<MemorySpace>& tally, double named_from = 0) {
  MostDosed m;
  const auto table = tally.powder;
  const int n = static_cast<int>(table.extent(0));
  if (!tally.on() || n == 0) return m;
  double largest = 0;
  Kokkos::parallel_reduce(
      "millfire::dissipation::largest_dose", grain_policy(exec, n),
      KOKKOS_LAMBDA(int i, double& best) {
        const double dose = table(i, 0) + table(i, 1) + table(i, 2);
        if (dose > best) best = dose;
      },
      Kokkos::Max<double>(largest));
  m.dose = largest;
  if (largest < named_from) return m;
  int first = n;
  Kokkos::parallel_reduce(
      "millfire::dissipation::first_of_largest_dose", grain_policy(exec, n),
      KOKKOS_LAMBDA(int i, int& lowest) {
        if (table(i, 0) + table(i, 1) + table(i, 2) == largest && i < lowest) lowest = i;
      },
      Kokkos::Min<int>(first));
  m.index = first < n ? first : -1;
  return m;
}

template <class ExecSpace, class MemorySpace>
DissipationTotals dissipation_totals(const ExecSpace& exec, const DissipationTally<MemorySpace>& tally) {
  DissipationTotals t;
  if (!tally.on()) return t;
  sum_in_chunks(exec, tally.powder, tally.partial, t.grains);
  sum_in_chunks(exec, tally.balls, tally.partial, t.balls);
  sum_in_chunks(exec, tally.powder_frictional, tally.partial, t.grains_frictional);
  sum_in_chunks(exec, tally.balls_frictional, tally.partial, t.balls_frictional);
  return t;
}

}  // namespace millfire
