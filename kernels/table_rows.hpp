#pragma once
// Three consecutive columns of a 2-D View read or written as one Vec3: the layout of every
// per-contact spring table (kernels/contact_history.hpp).
#include <Kokkos_Core.hpp>

#include "vec3.hpp"

namespace millfire::detail {

template <class V>
KOKKOS_FORCEINLINE_FUNCTION Vec3 row_at(const V& v, int i, int first) {
  return {v(i, first), v(i, first + 1), v(i, first + 2)};
}
template <class V>
KOKKOS_FORCEINLINE_FUNCTION void store_at(const V& v, int i, int first, Vec3 x) {
  v(i, first) = x.x;
  v(i, first + 1) = x.y;
  v(i, first + 2) = x.z;
}
// Whether the three values hold anything (a spring at rest is exactly zero).
template <class V>
KOKKOS_FORCEINLINE_FUNCTION bool row_is_nonzero(const V& v, int i, int first) {
  return v(i, first) != 0 || v(i, first + 1) != 0 || v(i, first + 2) != 0;
}

}  // namespace millfire::detail
