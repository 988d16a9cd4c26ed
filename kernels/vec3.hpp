#pragma once
// A plain 3-vector for kernels (kernels/vec3_data.hpp) and its arithmetic: trivially
// copyable, usable on every backend.
#include <Kokkos_Core.hpp>

#include "vec3_data.hpp"

namespace millfire {

KOKKOS_FORCEINLINE_FUNCTION Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
KOKKOS_FORCEINLINE_FUNCTION Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
KOKKOS_FORCEINLINE_FUNCTION Vec3 operator-(Vec3 a) { return {-a.x, -a.y, -a.z}; }
KOKKOS_FORCEINLINE_FUNCTION Vec3 operator*(double s, Vec3 a) { return {s * a.x, s * a.y, s * a.z}; }
KOKKOS_FORCEINLINE_FUNCTION double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
KOKKOS_FORCEINLINE_FUNCTION Vec3 cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

// A 3x3 matrix by rows, for linear maps folded once per step on the host.
struct Mat3 {
  Vec3 row0, row1, row2;
};

KOKKOS_FORCEINLINE_FUNCTION Vec3 operator*(const Mat3& m, Vec3 v) {
  return {dot(m.row0, v), dot(m.row1, v), dot(m.row2, v)};
}

}  // namespace millfire
