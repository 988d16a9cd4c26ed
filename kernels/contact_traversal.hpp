#pragma once
// The contacts of one body, in the one order every contact kernel visits them (the forces,
// the frictional forces, the energy): a grain's vial side, its vial base, the grains of its
// neighbour-list row, the balls; a ball's side, base, the other balls. A visitor is told of
// each candidate contact with its geometry and says what the contact does:
//   wall(WallPart, WallContact, shape)              each wall (overlap <= 0: not touching);
//                                                    shape() is R*, shape.area(d) the contact's
//                                                    area (kernels/cohesion_law.hpp)
//   grain(j, SpherePair)                             each touching grain of the full row
//   ball(b, SpherePair)                              each ball (each other ball), touching
//                                                    or not (SpherePair::touching)
// or, through the places of the row that own their pair (kernels/pair_ownership.hpp: each
// pair seen once), grain(j, SpherePair, RowPlace) and grain_apart(j, SpherePair, RowPlace),
// touching or not. The traversal computes no force: a new per-contact quantity is one
// visitor.
#include <Kokkos_Core.hpp>

#include "cohesion_law.hpp"
#include "contact_law.hpp"
#include "kernel_math.hpp"
#include "neighbor_list.hpp"
#include "vec3.hpp"
#include "vial_geometry.hpp"

namespace millfire {

struct ContactModel {
  VialGeometry vial;
  ContactLaws laws;
};

namespace detail {
template <class V>
KOKKOS_INLINE_FUNCTION Vec3 row(const V& v, int i) {
  return {v(i, 0), v(i, 1), v(i, 2)};
}

// R* of a sphere of radius a against the vial's side of radius R (concave): the geometric
// mean of its principal relative radii a and a R / (R - a). Against a base, R* = a.
KOKKOS_INLINE_FUNCTION double side_wall_radius(double a, double vial_radius) {
  return a / kmath::sqrt(1 - a / vial_radius);
}
}  // namespace detail

// A sphere of radius a against the side: R* as above, the contact area a plane's
// (kernels/cohesion_law.hpp).
struct SideContactShape {
  double a, vial_radius;
  KOKKOS_INLINE_FUNCTION double operator()() const { return detail::side_wall_radius(a, vial_radius); }
  KOKKOS_INLINE_FUNCTION double area(double overlap) const { return PlaneContactArea::area(a, overlap); }
  KOKKOS_INLINE_FUNCTION double area_integral(double overlap) const {
    return PlaneContactArea::area_integral(a, overlap);
  }
};

enum class WallPart { side, base };

// Sphere 1 against sphere 2: d = r1 - r2, |d|^2, and the radii's sum.
struct SpherePair {
  Vec3 d;
  double dist_sq, reach;
  KOKKOS_FORCEINLINE_FUNCTION bool touching() const { return dist_sq < reach * reach; }
};

template <class Bodies>
KOKKOS_FORCEINLINE_FUNCTION SpherePair sphere_pair(Vec3 r1, double a1, const Bodies& others, int j) {
  const Vec3 d = r1 - detail::row(others.position, j);
  const double reach = a1 + others.radius(j);
  return {d, dot(d, d), reach};
}

// A place of a grain's row: its offset k in the row and its index in the list's entries.
struct RowPlace {
  int k, place;
};

// The side, then the base. The side's contact is not computed for a body certainly clear
// of it (its overlap then reads 0).
template <class Visitor>
KOKKOS_FORCEINLINE_FUNCTION void visit_walls(const VialGeometry& vial, Vec3 r, double a, Visitor& visitor) {
  WallContact side;
  if (!clear_of_side(vial, r, a)) side = side_contact(vial, r, a);
  const double vial_radius = vial.radius;
  visitor.wall(WallPart::side, side, SideContactShape{a, vial_radius});
  visitor.wall(WallPart::base, base_contact(vial, r, a), BaseContactShape{a});
}

// Grain i's full row: each listed grain it touches (every pair seen from both sides).
template <class Rows, class Bodies, class Visitor>
KOKKOS_FORCEINLINE_FUNCTION void visit_full_row(const Rows& list, const Bodies& powder, int i, Vec3 ri, double ai,
                                                Visitor& visitor) {
  const int nn = list.size(i);
  for (int k = 0; k < nn; ++k) {
    const int j = list(i, k);
    const SpherePair p = sphere_pair(ri, ai, powder, j);
    if (p.touching()) visitor.grain(j, p);
  }
}

// Grain i's owned places (the pairs its row owns: each pair seen once), touching or not.
template <class Rows, class Index, class Bodies, class Visitor>
KOKKOS_FORCEINLINE_FUNCTION void visit_owned_row(const Rows& list, const Index& owned, const Index& owned_count,
                                                 const Bodies& powder, int i, Vec3 ri, double ai, Visitor& visitor) {
  const int first = list.start(i);
  for (int q = 0, owning = owned_count(i); q < owning; ++q) {
    const int k = owned(first + q), place = first + k, j = list(i, k);
    const SpherePair p = sphere_pair(ri, ai, powder, j);
    if (p.touching())
      visitor.grain(j, p, RowPlace{k, place});
    else
      visitor.grain_apart(j, p, RowPlace{k, place});
  }
}

// Body r, a against each ball (but `self`, a ball's own index; -1 for a grain).
template <class Bodies, class Visitor>
KOKKOS_FORCEINLINE_FUNCTION void visit_balls(const Bodies& balls, int self, Vec3 r, double a, Visitor& visitor) {
  for (int b = 0, n = balls.size(); b < n; ++b)
    if (b != self) visitor.ball(b, sphere_pair(r, a, balls, b));
}

// Grain i's contacts through its full row: walls, row, balls.
template <class Bodies, class Rows, class Visitor>
KOKKOS_FORCEINLINE_FUNCTION void visit_grain_contacts(const VialGeometry& vial, const Bodies& powder,
                                                      const Bodies& balls, const Rows& list, int i, Visitor& visitor) {
  const Vec3 ri = detail::row(powder.position, i);
  const double ai = powder.radius(i);
  visit_walls(vial, ri, ai, visitor);
  visit_full_row(list, powder, i, ri, ai, visitor);
  visit_balls(balls, -1, ri, ai, visitor);
}

// Grain i's contacts through the places its row owns: walls, owned places, balls.
template <class Bodies, class Rows, class Index, class Visitor>
KOKKOS_FORCEINLINE_FUNCTION void visit_owned_grain_contacts(const VialGeometry& vial, const Bodies& powder,
                                                            const Bodies& balls, const Rows& list, const Index& owned,
                                                            const Index& owned_count, int i, Visitor& visitor) {
  const Vec3 ri = detail::row(powder.position, i);
  const double ai = powder.radius(i);
  visit_walls(vial, ri, ai, visitor);
  visit_owned_row(list, owned, owned_count, powder, i, ri, ai, visitor);
  visit_balls(balls, -1, ri, ai, visitor);
}

// Ball b's contacts: walls, the other balls.
template <class Bodies, class Visitor>
KOKKOS_FORCEINLINE_FUNCTION void visit_ball_contacts(const VialGeometry& vial, const Bodies& balls, int b,
                                                     Visitor& visitor) {
  const Vec3 rb = detail::row(balls.position, b);
  const double ab = balls.radius(b);
  visit_walls(vial, rb, ab, visitor);
  visit_balls(balls, b, rb, ab, visitor);
}

}  // namespace millfire
