#pragma once
// 3D walls that are closed triangle meshes, and generators for the standard solids.
//
// A mesh wall is closed and oriented: its triangles are counter-clockwise seen from outside the
// enclosed volume, so the right-hand normal (b - a) x (c - a) points out of it (as in STL and
// OBJ files). The fluid is the enclosed volume or its complement. `validate` refuses a mesh
// with a degenerate or repeated triangle, an open or non-manifold edge, an inconsistent
// orientation, a self-intersection, a non-finite or far vertex, naming the entry
// ("wall.triangles[12]: degenerate ..."), before any work.

#include <array>
#include <vector>

#include "sphbim/polygon_wall.hpp"
#include "sphbim/types.hpp"

namespace sphbim {

/// A closed, outward-oriented triangle mesh in absolute coordinates (the scene frame).
struct MeshSpec {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> triangles;  ///< indices into `vertices`
  FluidSide fluid = FluidSide::inside;
  bool operator==(const MeshSpec&) const = default;
};

// Generators: closed outward meshes of simple solids. Bad arguments (an empty box, a polygon
// that is not simple and counter-clockwise, too few segments) throw std::invalid_argument
// naming the argument.

/// The box [lo, hi]: 8 vertices, 12 triangles.
MeshSpec box_mesh(const Vec3& lo, const Vec3& hi, FluidSide fluid);
/// The right prism over a simple counter-clockwise polygon in the xy plane, from z0 to z1 > z0:
/// its vertical edges have the polygon's dihedral angles.
MeshSpec prism_mesh(const std::vector<Vec2>& polygon, Scalar z0, Scalar z1, FluidSide fluid);
/// The prism over a regular `segments`-gon of circumradius `radius` about the z axis, from
/// z = 0 to z = height.
MeshSpec cylinder_mesh(Scalar radius, Scalar height, int segments, FluidSide fluid);
/// The icosphere of `radius` about the origin: 20 4^subdivisions triangles (0 to 8).
MeshSpec sphere_mesh(Scalar radius, int subdivisions, FluidSide fluid);

}  // namespace sphbim
