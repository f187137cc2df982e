#pragma once
// The solid angle of a triangle seen from a point, and from it the winding number of a closed
// triangle mesh: the fraction of the sphere of directions about x that the mesh covers, 1 inside
// a closed outward-oriented mesh, 0 outside, and the fraction of the fluid's side on it (1/2 on
// a face, alpha / 2 pi on an edge of dihedral angle alpha). One formula serves the particles'
// inside test and the wall factor's far part (a radial kernel beyond its support is 1/(4 pi r^2)).

#include <Eigen/Geometry>
#include <cmath>

#include "sphbim/types.hpp"

namespace sphbim::detail {

/// The signed solid angle of triangle (a, b, c) seen from x (Van Oosterom and Strackee, IEEE
/// Trans. Biomed. Eng. 30 (1983) 125): positive when x is on the side opposite the right-hand
/// normal (b - a) x (c - a), that is inside a closed mesh whose normals point out. In (-2 pi,
/// 2 pi]; 0 when x lies in the triangle's plane outside it, and an atan2 of 0/negative (2 pi or
/// -2 pi's limit) on the triangle itself, which callers on a wall must not rely on.
inline Scalar triangle_solid_angle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& x) {
  const Vec3 p = a - x, q = b - x, r = c - x;
  const Scalar lp = p.norm(), lq = q.norm(), lr = r.norm();
  const Scalar triple = p.dot(q.cross(r));
  const Scalar denominator = lp * lq * lr + p.dot(q) * lr + q.dot(r) * lp + r.dot(p) * lq;
  return 2.0 * std::atan2(triple, denominator);
}

}  // namespace sphbim::detail
