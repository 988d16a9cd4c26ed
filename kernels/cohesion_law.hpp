#pragma once
// The cohesive part of a contact law (docs/model.md section 4, "Cohesion"): the simplified
// JKR model of LIGGGHTS' `cohesion sjkr`, an attraction F_c = k A along the normal while
// the surfaces overlap, A the area of the overlap's contact circle and k the pair's
// cohesion energy density (J/m^3). It is added after the normal law's clamp, and the
// tangential and rolling laws see the normal law's force without it (LIGGGHTS'
// `tangential_reduce on`): cohesion neither raises nor lowers the Coulomb limit.
//
// The contact's shape gives the kernels R* (for Hertz's law) and A (for cohesion):
//   two spheres  A = (pi/4) (d - a1 - a2)(d + a1 - a2)(d - a1 + a2)(d + a1 + a2) / d^2, the
//                circle where the two spheres' surfaces cross at distance d
//   a wall       A = pi delta (2a - delta), a sphere cut by a plane (the side wall too)
#include <Kokkos_Core.hpp>

#include "kernel_math.hpp"

namespace millfire {

inline constexpr double kernel_pi = 3.14159265358979323846;

struct CohesionLaw {
  double energy_density = 0;  // k, J/m^3 (0: none)

  KOKKOS_INLINE_FUNCTION bool on() const { return energy_density > 0; }
  // The attraction's magnitude over contact area A.
  KOKKOS_INLINE_FUNCTION double force(double area) const { return energy_density * area; }
};

// Two spheres of radii a1, a2 (reach = a1 + a2) at overlap delta = reach - d.
struct SphereContactShape {
  double a1, a2, reach;

  KOKKOS_INLINE_FUNCTION double operator()() const { return a1 * a2 / reach; }  // R*
  KOKKOS_INLINE_FUNCTION double area(double overlap) const {
    const double d = reach - overlap;
    return 0.25 * kernel_pi * overlap * (2 * a1 - overlap) * (2 * a2 - overlap) * (2 * reach - overlap) / (d * d);
  }
  // The integral of A over the overlap from 0 to delta, (pi/4) delta^2 ((4 a1 a2 - S delta)
  // / (S - delta) - delta/3) with S = a1 + a2 (the plane's as a2 grows).
  KOKKOS_INLINE_FUNCTION double area_integral(double overlap) const {
    return 0.25 * kernel_pi * overlap * overlap * ((4 * a1 * a2 - reach * overlap) / (reach - overlap) - overlap / 3);
  }
};

// A sphere of radius a against a wall (R* = a at the flat base).
struct PlaneContactArea {
  KOKKOS_INLINE_FUNCTION static double area(double a, double overlap) {
    return kernel_pi * overlap * (2 * a - overlap);
  }
  KOKKOS_INLINE_FUNCTION static double area_integral(double a, double overlap) {
    return kernel_pi * overlap * overlap * (a - overlap / 3);
  }
};
struct BaseContactShape {
  double a;
  KOKKOS_INLINE_FUNCTION double operator()() const { return a; }
  KOKKOS_INLINE_FUNCTION double area(double overlap) const { return PlaneContactArea::area(a, overlap); }
  KOKKOS_INLINE_FUNCTION double area_integral(double overlap) const {
    return PlaneContactArea::area_integral(a, overlap);
  }
};

}  // namespace millfire
