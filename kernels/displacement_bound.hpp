#pragma once
// How far the powder has moved since the neighbour list was built, in the form the rebuild
// test needs. A pair (i, j) missing from the list was at least list_radius apart at the
// build, so it can be inside the interaction radius now only if |d_i - d_j| > skin, where
// d is a grain's displacement since the build. For any common shift c,
//   |d_i - d_j| = |(d_i - c) - (d_j - c)| <= |d_i - c| + |d_j - c| <= e_1 + e_2,
// with e_1 >= e_2 the two largest |d_k - c|. So the list stays exact while e_1 + e_2 <=
// skin: a powder bed that flies across the vial as a block (large d, small d - c) or one
// grain thrown by the ball (large e_1, small e_2) no longer forces a rebuild, where the
// classic test 2 max|d| > skin did. c is best near the centre of the displacements.
// Grains with |d_k - c| beyond an escape distance (half the skin) are counted apart: when
// e_1 + e_2 fails, pairs of two grains that did not escape are still safe, and the escaped
// grains' own pairs can be checked one by one (kernels/escaped_grains.hpp). The bounding
// box of the d's of the grains that stayed, reduced alongside, gives the next step its c,
// which so follows the powder rather than the few grains the ball threw.
#include <Kokkos_Core.hpp>
#include <cmath>

#include "merging_reducer.hpp"
#include "vec3.hpp"

namespace millfire {

struct DisplacementBound {
  double lower[3], upper[3];   // bounding box of the d_k within the escape distance, m
  double first_sq, second_sq;  // the two largest |d_k - c|^2, m^2
  int escaped;                 // grains beyond the escape distance
  int non_finite;              // grains whose position is NaN or infinite

  KOKKOS_INLINE_FUNCTION void clear() {
    for (int a = 0; a < 3; ++a) {
      lower[a] = 1e300;
      upper[a] = -1e300;
    }
    first_sq = second_sq = 0;
    escaped = non_finite = 0;
  }
  // Adds displacement d; returns whether it is farther than sqrt(escape_sq) from `shift`.
  KOKKOS_FORCEINLINE_FUNCTION bool add(const Vec3& d, const Vec3& shift, double escape_sq) {
    const Vec3 e = d - shift;
    const double e_sq = dot(e, e);
    if (!(e_sq < 1e300)) ++non_finite;  // NaN compares false
    if (e_sq > first_sq) {
      second_sq = first_sq;
      first_sq = e_sq;
    } else if (e_sq > second_sq) {
      second_sq = e_sq;
    }
    if (e_sq > escape_sq) {
      ++escaped;
      return true;
    }
    const double v[3] = {d.x, d.y, d.z};
    for (int a = 0; a < 3; ++a) {
      lower[a] = v[a] < lower[a] ? v[a] : lower[a];
      upper[a] = v[a] > upper[a] ? v[a] : upper[a];
    }
    return false;
  }
  // Whether some grain stayed within the escape distance.
  bool any_stayed() const { return lower[0] <= upper[0]; }
  // The common shift for the next test: the centre of the bounding box of the grains that
  // stayed (`fallback` when none did).
  Vec3 centre(Vec3 fallback) const {
    if (!any_stayed()) return fallback;
    return {0.5 * (lower[0] + upper[0]), 0.5 * (lower[1] + upper[1]), 0.5 * (lower[2] + upper[2])};
  }
  // e_1 + e_2, m.
  double largest_pair_separation_change() const { return std::sqrt(first_sq) + std::sqrt(second_sq); }
};

// Merges two partial bounds; written for both plain and volatile operands (Kokkos < 3.7
// joins through volatile references).
template <class Into, class From>
KOKKOS_INLINE_FUNCTION void merge_displacement_bounds(Into& into, const From& from) {
  for (int a = 0; a < 3; ++a) {
    if (from.lower[a] < into.lower[a]) into.lower[a] = from.lower[a];
    if (from.upper[a] > into.upper[a]) into.upper[a] = from.upper[a];
  }
  into.escaped += from.escaped;
  into.non_finite += from.non_finite;
  const double a1 = into.first_sq, a2 = into.second_sq, b1 = from.first_sq, b2 = from.second_sq;
  const double low = a1 < b1 ? a1 : b1, rest = a2 > b2 ? a2 : b2;
  into.first_sq = a1 > b1 ? a1 : b1;
  into.second_sq = low > rest ? low : rest;
}

// Kokkos reducer over DisplacementBound, result on the host.
struct DisplacementBoundMerge {
  template <class Into, class From>
  KOKKOS_INLINE_FUNCTION static void join(Into& into, const From& from) {
    merge_displacement_bounds(into, from);
  }
  KOKKOS_INLINE_FUNCTION static void init(DisplacementBound& v) { v.clear(); }
};
using DisplacementBoundReducer = MergingReducer<DisplacementBound, DisplacementBoundMerge>;

}  // namespace millfire
