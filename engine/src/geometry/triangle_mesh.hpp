#pragma once
// A closed, oriented triangle mesh: the 3D wall ("wall": {"type": "mesh", ...}).
// Triangles are counter-clockwise seen from outside the enclosed volume, so the right-hand
// normal (b - a) x (c - a) points out (as in STL and OBJ). check_mesh refuses what is not such a
// mesh, naming the offending entry; the queries assume a mesh that passed it.

#include <array>
#include <span>
#include <string>
#include <vector>

#include "sphbim/types.hpp"

namespace sphbim::detail {

struct TriangleMesh {
  std::vector<Vec3> vertices;
  /// Indices into `vertices`, counter-clockwise seen from outside.
  std::vector<std::array<int, 3>> triangles;
};

/// Throws InvalidScene unless `mesh` is a closed, consistently outward-oriented, non
/// self-intersecting triangle mesh enclosing a positive volume. The checks, in order, with the
/// key of the first failure (`key` is the mesh's own, e.g. "wall"):
///  1. a vertex not finite or with |coordinate| > max_coordinate: key.vertices[i];
///  2. fewer than 4 triangles: key.triangles;
///  3. a vertex index out of range: key.triangles[t];
///  4. a degenerate triangle (a repeated vertex, or area <= 1e-12 of its longest edge squared):
///     key.triangles[t];
///  5. a triangle with the vertex set of an earlier one: key.triangles[t] "repeats ...[s]";
///  6. an edge used by one triangle (open) or by more than two (non-manifold): the lowest
///     triangle using such an edge;
///  7. an edge traversed the same way by both its triangles: the triangle with the most such
///     edges (a flipped triangle disagrees with all three neighbours), naming a neighbour;
///  8. two triangles meeting other than along their shared vertices or edge: key.triangles[t]
///     "intersects key.triangles[s]", the lowest such pair (t < s);
///  9. an enclosed volume <= 0 (inside out, or nothing enclosed): key.triangles.
/// Self-intersection is found through a uniform grid over the triangles' boxes and a
/// triangle-triangle test with tolerances of 1e-10 of the mesh's extent.
void check_mesh(const TriangleMesh& mesh, const std::string& key, Scalar max_coordinate);

/// The signed enclosed volume, sum over triangles of a . (b x c) / 6 (divergence theorem):
/// positive for an outward-oriented closed mesh.
Scalar enclosed_volume(const TriangleMesh& mesh);

/// The generalized winding number, sum of the triangles' solid angles over 4 pi: 1 inside a
/// closed outward mesh, 0 outside. Exact arithmetic aside, undecided on the surface itself.
Scalar winding_number(const TriangleMesh& mesh, const Vec3& p);
/// The same of the mesh given by its parts (as the references take it).
Scalar winding_number(std::span<const Vec3> vertices, std::span<const std::array<int, 3>> triangles,
                      const Vec3& p);

/// Whether p is inside the mesh: winding number above 1/2.
bool inside(const TriangleMesh& mesh, const Vec3& p);

/// The closest point of triangle (a, b, c) to p (Ericson, Real-Time Collision Detection 5.1.5:
/// the Voronoi regions of the vertices, edges and face, exactly).
Vec3 closest_point_on_triangle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& p);

/// The unsigned distance from p to the closest triangle (exact point-triangle distance, every
/// triangle visited).
Scalar distance_to_mesh(const TriangleMesh& mesh, const Vec3& p);

/// An upper bound of k . y over the fluid (the mesh's inside or outside) within the closed ball
/// |y - x| <= radius, for an exponential's exponent. The largest of a linear function over the
/// fluid in the ball is on that set's boundary: on the sphere, where it has no maximum but the
/// ball's top x + radius k / |k|, or on the triangles within the ball. So it is the top's value
/// if the fluid holds the top, else the largest over those triangles of the lesser of the
/// vertices' values and the value over the disc where the triangle's plane meets the ball:
/// exact when the ball holds the triangle or its disc's highest point lies on the triangle.
Scalar max_linear_over_fluid(std::span<const Vec3> vertices,
                             std::span<const std::array<int, 3>> triangles, bool fluid_inside,
                             const Vec3& x, const Vec3& k, Scalar radius);

/// Whether triangles (a0, a1, a2) and (b0, b1, b2), sharing no vertex, meet (touching counts,
/// within `eps`): Moller's interval test along the planes' line, edge tests when coplanar.
bool triangles_intersect(const std::array<Vec3, 3>& a, const std::array<Vec3, 3>& b, Scalar eps);

}  // namespace sphbim::detail
