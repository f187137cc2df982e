#pragma once
// Closed outward triangle meshes of simple solids, counter-clockwise seen from outside: for the
// tests, and later for scenes that name a box, prism, cylinder or sphere wall. Bad arguments
// throw std::invalid_argument naming the argument.

#include <vector>

#include "geometry/triangle_mesh.hpp"

namespace sphbim::detail {

/// The box [lo, hi]: 8 vertices, 12 triangles (two per face). Needs lo < hi in each coordinate.
TriangleMesh mesh_box(const Vec3& lo, const Vec3& hi);

/// The right prism over `polygon` (a simple polygon, counter-clockwise in the xy plane, convex
/// or not, without repeated or collinear consecutive vertices) from z0 to z1 > z0: two quads'
/// worth of triangles per side and the two caps triangulated by ear clipping (n - 2 each).
TriangleMesh mesh_prism(const std::vector<Vec2>& polygon, Scalar z0, Scalar z1);

/// The prism over a regular `segments`-gon of circumradius `radius` about the z axis, from
/// z = 0 to z = height; each cap is a fan about its centre. Volume (segments / 2) r^2
/// sin(2 pi / segments) height.
TriangleMesh mesh_cylinder(Scalar radius, Scalar height, int segments);

/// The icosphere about the origin: an icosahedron whose triangles are split into four
/// `subdivisions` times (20 4^subdivisions triangles, 0 <= subdivisions <= 8), every vertex
/// projected onto the sphere of `radius`.
TriangleMesh mesh_sphere(Scalar radius, int subdivisions);

/// The triangles (indices into `polygon`, counter-clockwise) of a simple counter-clockwise
/// polygon by ear clipping: n - 2 of them.
std::vector<std::array<int, 3>> triangulate_polygon(const std::vector<Vec2>& polygon);

}  // namespace sphbim::detail
