#pragma once
// The particle and face parts of a 3D wall that is a closed triangle mesh, in units of R, on a
// mesh that passed check_mesh: the lattice sites strictly inside the fluid (the mesh's inside,
// or its outside) and a union of balls, the face quadrature points about a probe, the signed
// distance and the bound of a linear exponent.
//
// Sites. A lattice line along z at (X, Y) is cut by the triangles whose (x, y) projection
// covers (X, Y); a uniform 2D grid of the triangles' (x, y) boxes, built once, gives those
// candidates. Whether the line crosses a triangle is decided with exact orientation predicates
// on the projected triangle (a floating-point filter, then an exact expansion), and a point of
// the line on a projected edge or vertex is resolved by simulation of simplicity: the line is
// moved to (X + e, Y + e^2) for an infinitesimal e > 0. The signs being exact and the
// perturbation the line's alone, an edge's two triangles always see the line on opposite sides
// of it, and the perturbed line, which meets no edge or vertex, crosses the mesh an exact,
// consistent number of times: no crossing is counted twice or missed at an edge or a vertex,
// and the winding along the line is exact.
//
// A site on the wall is not strictly inside the fluid and is excluded:
//  - on a face crossed by the line: the crossing's z (exact for a horizontal face, and at a
//    vertex, where it is the vertex's own z, and on a tilted face whose plane's z is exact in
//    doubles; otherwise rounded, and a site within round-off of a tilted face takes the
//    rounded crossing's side);
//  - on a vertical face, a vertical edge, or an edge or vertex the line passes through (the
//    unperturbed (X, Y) exactly on the projection): the z's of the wall on the line there are
//    excluded explicitly, so a box face on a lattice plane keeps its sites out of both the
//    inside and the outside.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "geometry/lattice.hpp"
#include "geometry/triangle_mesh.hpp"
#include "geometry/wall_geometry.hpp"

namespace sphbim::detail {

/// How the mesh's triangles are tiled by face points: each triangle is cut into n^2 similar
/// ones, n = subdivisions_for(its longest edge, w, max_subdivisions), each carrying
/// triangle_rule(degree).
struct MeshFaceRule {
  Scalar w = 0.25;  ///< dl / R: the longest edge of a sub-triangle is at most w
  int degree = 3;   ///< exactness degree of the rule on each sub-triangle (1..8)
  int max_subdivisions = 1 << 12;
};

/// The orientation of P against the directed segment u -> v in the (x, y) plane, exactly:
/// +1 when P is to the left, -1 to the right, 0 on its line. Exact for finite inputs whose
/// products do not underflow (|coordinates| above ~1e-150 or zero).
int orient2d_exact(const Vec3& u, const Vec3& v, Scalar px, Scalar py);

class MeshLattice {
 public:
  /// `mesh` in units of R, checked; `fluid_inside`: the fluid is the enclosed volume.
  MeshLattice(TriangleMesh mesh, bool fluid_inside);

  const TriangleMesh& mesh() const { return mesh_; }
  bool fluid_inside() const { return fluid_inside_; }

  /// Runs of the lattice sites strictly inside the fluid and the union of `balls`, line by line
  /// in increasing (i, k), handed to `sink` in chunks (WallGeometry::visit_site_runs).
  void visit_site_runs(const Lattice& lattice, std::span<const Ball> balls, RunSink sink) const;

  /// Strictly inside the fluid, by the same line test as the sites (a point on the wall is not).
  bool contains(const Vec3& p) const;

  /// The distance to the mesh, positive in the fluid (zero on the wall).
  Scalar signed_distance(const Vec3& p) const;

  /// An upper bound of k . y over the fluid points y within `radius` of x
  /// (max_linear_over_fluid): the exponent a layer reaches in the fluid, not behind the wall.
  Scalar max_linear_in_ball(const Vec3& x, const Vec3& k, Scalar radius) const;

  /// The face points strictly inside the unit ball about x (|y - x| < 1): position, unit
  /// normal out of the fluid, weight (area), in chunks. Only the triangles whose bounding box
  /// reaches the unit ball are subdivided, and of those only the rows of sub-triangles that
  /// can reach it are walked; the points are those of for_each_subdivision_point.
  void face_points(const MeshFaceRule& rule, const Vec3& x, FaceSink sink) const;

  /// An upper bound of the number of face points about x: over the triangles whose box reaches
  /// the unit ball, min(n^2, ceil(pi ((1 + w)^2 - delta^2) n^2 / area) + 1) sub-triangles, delta
  /// the distance from x to the triangle's plane (a sub-triangle reaching the unit ball lies in
  /// the ball of radius 1 + w, whose section by that plane is a disc of that squared radius, and
  /// the sub-triangles are disjoint of area area / n^2), times the rule's points.
  std::size_t face_points_bound(const MeshFaceRule& rule, const Vec3& x) const;

  /// The same bound valid for every probe: the sum over all triangles (pessimistic for a mesh
  /// much larger than the support, exact in the sense of never being exceeded).
  std::size_t face_points_bound(const MeshFaceRule& rule) const;

 private:
  struct Triangle {
    std::array<int, 3> v{};
    Scalar x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0, z_lo = 0, z_hi = 0;
    int orientation = 0;         ///< exact sign of the (x, y) projection's area; 0: vertical
    Vec3 normal = Vec3::Zero();  ///< (b - a) x (c - a), out of the enclosed volume
    Scalar longest_edge = 0, area = 0;
  };
  struct Crossing {
    Scalar z = 0;
    int sign = 0;  ///< +1 entering the enclosed volume going up, -1 leaving it
  };

  /// A triangle in a cell of the grid, with its (x, y) box: a line rejects most candidates
  /// reading one cell's entries in order.
  struct CellEntry {
    Scalar x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0;
    int triangle = 0;
  };
  void build_grid();
  /// The crossings (sorted by z) and the wall's z's on the unperturbed line (X, Y), into the
  /// scratch crossings_ and excluded_.
  void cut_line(Scalar X, Scalar Y) const;
  /// Whether the enclosed volume's winding (after the cut_line crossings) at z is inside.
  bool fluid_at(Scalar z) const;
  /// Cuts the line (X, Y) and says where it lies over z in [lo, hi].
  LineSide line_side(Scalar X, Scalar Y, Scalar lo, Scalar hi) const;
  /// The line's fluid site intervals whose z lies in [lo, hi], from cut_line's scratch.
  void line_intervals(const Lattice& lattice, Scalar lo, Scalar hi,
                      std::vector<std::int64_t>& out) const;
  std::span<const CellEntry> candidates(Scalar X, Scalar Y) const;

  TriangleMesh mesh_;
  bool fluid_inside_ = true;
  std::vector<Triangle> triangles_;
  // The grid of the triangles' (x, y) boxes: cell (cx, cy) lists cell_entries_[cell_start_[c]
  // .. cell_start_[c + 1]), c = cy * nx_ + cx.
  Scalar grid_x0_ = 0, grid_y0_ = 0, grid_x1_ = 0, grid_y1_ = 0, cell_ = 1;
  int nx_ = 1, ny_ = 1;
  std::vector<int> cell_start_;
  std::vector<CellEntry> cell_entries_;

  // Scratch of the queries (one geometry per thread, as the other geometries).
  mutable std::vector<Crossing> crossings_;
  mutable std::vector<Scalar> excluded_;  ///< closed z intervals lo0, hi0, lo1, hi1, ...
  mutable std::vector<std::int64_t> subtract_;
  mutable std::vector<SiteRun> runs_;
  mutable std::vector<std::int64_t> wanted_, allowed_;
  mutable std::vector<FacePoint> chunk_;
};

}  // namespace sphbim::detail
