#pragma once
// A closed triangle mesh in 3D as the pipeline sees it, composed of the mesh's parts: its
// lattice sites and face points (mesh_lattice.hpp), gamma and grad gamma by the divergence
// theorem (mesh_wall_factor.hpp), and the references by signed cones (mesh_fluid_reference.hpp,
// mesh_boundary_reference.hpp). A mesh has no 2D section: it computes its references itself.
//
// The faces: each triangle is cut into n^2 similar triangles, n = ceil(longest edge / dl), each
// carrying the symmetric triangle rule of degree 2 points_per_face - 1 (1: the centroid, the
// paper's face-centre rule; k: the exactness degree of k Gauss points per direction on the
// plane's square faces), so points_per_face is 1 to 4.

#include "geometry/faces.hpp"
#include "geometry/mesh_lattice.hpp"
#include "geometry/wall_geometry.hpp"

namespace sphbim::detail {

/// The triangle rule degree of `points_per_face` on a mesh (1..4 -> 1, 3, 5, 7).
inline int mesh_rule_degree(int points_per_face) {
  return 2 * points_per_face - 1;
}
inline constexpr int kMaxMeshPointsPerFace = 4;
/// The most subdivisions of one triangle per edge (n^2 faces), the bound before any layout.
inline constexpr int kMaxMeshSubdivisions = 1 << 12;

class MeshGeometry final : public WallGeometry {
 public:
  /// `mesh` in units of R, checked (check_mesh).
  MeshGeometry(TriangleMesh mesh, bool fluid_inside);

  void visit_site_runs(const Lattice& lattice, std::span<const Ball> balls,
                       RunSink sink) const override {
    lattice_.visit_site_runs(lattice, balls, sink);
  }
  void face_points(const FaceLayout& faces, const Vec3& x, FaceSink sink) const override;
  void face_lines(const FaceLayout&, const Vec3&, std::vector<FaceLine>& out) const override {
    out.clear();
  }
  Scalar face_points_bound(Scalar w, int points_per_face, const Vec3& x) const override;
  WallFactorAt wall_factor(const Kernel& unit_kernel, const Vec3& x) const override;
  void references(const Kernel& unit_kernel, std::span<const Field> unit_fields, Operator op,
                  const Vec3& x, ReferenceRequest request, Scalar gamma,
                  std::span<ReferenceSet> out) const override;
  bool contains(const Vec3& p) const override { return lattice_.contains(p); }
  Scalar signed_distance(const Vec3& p) const override { return lattice_.signed_distance(p); }
  bool is_half_space() const override { return false; }
  Scalar max_linear_in_ball(const Vec3& x, const Vec3& k, Scalar radius) const override {
    return lattice_.max_linear_in_ball(x, k, radius);
  }

 private:
  MeshLattice lattice_;
  Scalar longest_edge_ = 0;
};

}  // namespace sphbim::detail
