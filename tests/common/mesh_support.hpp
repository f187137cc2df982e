#pragma once
// Shared by the mesh file and `sphbim mesh` tests.

#include <array>
#include <cstddef>
#include <vector>

#include "sphbim/mesh_wall.hpp"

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

}  // namespace sphbim::test
