#pragma once
// Shared by the mesh wall, mesh file and `sphbim mesh` tests.

#include <array>
#include <cstddef>
#include <vector>

#include "sphbim/mesh_wall.hpp"
#include "sphbim/scene.hpp"

namespace sphbim::test {

/// `mesh` with its vertices renumbered in order of first appearance in the triangle list: the
/// numbering STL reading gives, since STL lists corners, not vertices.
inline MeshSpec in_first_appearance_order(const MeshSpec& mesh) {
  MeshSpec out;
  out.fluid = mesh.fluid;
  std::vector<int> renamed(mesh.vertices.size(), -1);
  for (const auto& t : mesh.triangles) {
    std::array<int, 3> u{};
    for (std::size_t c = 0; c < 3; ++c) {
      int& r = renamed[static_cast<std::size_t>(t[c])];
      if (r < 0) {
        r = static_cast<int>(out.vertices.size());
        out.vertices.push_back(mesh.vertices[static_cast<std::size_t>(t[c])]);
      }
      u[c] = r;
    }
    out.triangles.push_back(u);
  }
  return out;
}

/// A 3D scene whose wall is the box [0, side]^3 with the fluid inside, the lattice offset by half
/// a spacing in every direction (no site on the walls' planes), and `probes`.
inline Scene box_scene(Scalar side, std::vector<Vec3> probes) {
  Scene s;
  s.dimension = 3;
  s.wall = box_mesh(Vec3::Zero(), Vec3::Constant(side), FluidSide::inside);
  s.particles.offset = Vec3::Constant(0.5);
  s.probes = PointProbes{std::move(probes)};
  return s;
}

}  // namespace sphbim::test
