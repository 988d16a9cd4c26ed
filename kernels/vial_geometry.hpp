#pragma once
// The inside of the flat-ended cylinder (docs/model.md section 3), axis = vial-frame x.
#include "impact_event.hpp"  // Wall
#include "kernel_math.hpp"
#include "vec3.hpp"

namespace millfire {

struct VialGeometry {
  double radius = 0;       // Rv, m
  double half_length = 0;  // Lh, m
};

// One wall contact: overlap > 0 means touching; normal points into the vial.
struct WallContact {
  double overlap = 0;
  Vec3 normal;
};

KOKKOS_INLINE_FUNCTION WallContact side_contact(const VialGeometry& v, Vec3 r, double a) {
  const double rho = kmath::sqrt(r.y * r.y + r.z * r.z);
  WallContact c;
  c.overlap = a - (v.radius - rho);
  if (rho > 0) c.normal = {0.0, -r.y / rho, -r.z / rho};
  return c;
}

// True when a body is certainly clear of the side wall, told from the squares short of the
// boundary by a relative 1e-9 so that rounding never decides: the force loop then skips
// side_contact's sqrt and two divisions for the many grains away from the side.
KOKKOS_INLINE_FUNCTION bool clear_of_side(const VialGeometry& v, Vec3 r, double a) {
  const double clear = v.radius - a;
  return clear > 0 && r.y * r.y + r.z * r.z < (1 - 1e-9) * clear * clear;
}

KOKKOS_INLINE_FUNCTION WallContact base_contact(const VialGeometry& v, Vec3 r, double a) {
  WallContact c;
  c.overlap = a - (v.half_length - kmath::fabs(r.x));
  c.normal = {r.x > 0 ? -1.0 : 1.0, 0.0, 0.0};
  return c;
}

}  // namespace millfire
