#pragma once
// Mesh walls in files and in JSON: STL (binary and ASCII) and Wavefront OBJ read into a
// sphbim::MeshSpec, and written back, and the scene JSON of a mesh wall.
//
// Reading parses only: whether the mesh is closed, oriented and free of self-intersections is
// the engine's validation, done when the scene is. Every refusal is an InputError with key
// "wall.file" whose message names the file and, for text formats, the line.
//
// Vertex numbering. OBJ keeps the file's `v` order (unreferenced vertices included). STL lists
// the three corners of every triangle: corners with equal coordinates (exactly, no tolerance;
// -0 and +0 count as equal) are merged into one vertex, numbered in order of first appearance
// in the triangle list, so the triangles of a closed solid share their edges again.

#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <string>

#include "io/json_input.hpp"
#include "sphbim/mesh_wall.hpp"

namespace sphbim::io {

struct MeshFileLimits {
  std::uintmax_t max_bytes = std::uintmax_t{1} << 30;  ///< refuse larger files before reading
  std::size_t max_triangles = 10'000'000;              ///< after fan triangulation of OBJ polygons
  /// OBJ: refuse more `v` lines than the triangles could reference (3 per triangle).
  std::size_t max_vertices() const { return 3 * max_triangles; }
};

/// The mesh in `path`, by its extension (.stl or .obj, any case); `fluid` is left at its
/// default. Binary STL is told from ASCII by its size, 84 + 50 n bytes for the n triangles its
/// header counts (binary files often begin with "solid" too). Throws InputError("wall.file").
MeshSpec read_mesh_file(const std::string& path, const MeshFileLimits& limits = {});

/// Binary STL: single precision, so vertices round to the nearest float; each facet's normal
/// is the unit right-hand normal of its corners (zero for a degenerate triangle).
void write_stl(const MeshSpec& mesh, std::ostream& out);
/// ASCII STL with every coordinate in the shortest decimal that reads back to the same double.
void write_stl_ascii(const MeshSpec& mesh, std::ostream& out);
/// OBJ: `v x y z` (shortest round-trip decimals) and `f i j k` (1-based) lines.
void write_obj(const MeshSpec& mesh, std::ostream& out);

/// The scene JSON of a mesh wall: {"type": "mesh", "vertices": [[x, y, z], ...],
/// "triangles": [[i, j, k], ...], "fluid": "inside" | "outside"}; numbers as nlohmann dumps
/// them, which read back to the same doubles.
Json mesh_wall_json(const MeshSpec& mesh);

}  // namespace sphbim::io
