#include "geometry/mesh_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "geometry/mesh_wall_factor.hpp"
#include "numerics/mesh_boundary_reference.hpp"
#include "numerics/mesh_fluid_reference.hpp"
#include "numerics/triangle_rules.hpp"
#include "sphbim/scene.hpp"

namespace sphbim::detail {

namespace {

MeshFaceRule rule_of(Scalar w, int points_per_face) {
  MeshFaceRule rule;
  rule.w = w;
  rule.degree = mesh_rule_degree(points_per_face);
  rule.max_subdivisions = kMaxMeshSubdivisions;
  return rule;
}

}  // namespace

MeshGeometry::MeshGeometry(TriangleMesh mesh, bool fluid_inside)
    : lattice_(std::move(mesh), fluid_inside) {
  const auto& V = lattice_.mesh().vertices;
  for (const auto& t : lattice_.mesh().triangles)
    longest_edge_ = std::max(longest_edge_, longest_edge(V[t[0]], V[t[1]], V[t[2]]));
}

void MeshGeometry::face_points(const FaceLayout& faces, const Vec3& x, FaceSink sink) const {
  lattice_.face_points(rule_of(faces.w, faces.points_per_face), x, sink);
}

Scalar MeshGeometry::face_points_bound(Scalar w, int points_per_face, const Vec3& x) const {
  // The subdivisions are bounded before they are laid out: n^2 faces of the longest triangle.
  if (longest_edge_ / w > kMaxMeshSubdivisions)
    throw InvalidScene("faces.R_over_dl", "would cut the wall's longest triangle into more than " +
                                              std::to_string(kMaxMeshSubdivisions) +
                                              "^2 faces (its edge is " +
                                              std::to_string(longest_edge_) + " R)");
  return static_cast<Scalar>(lattice_.face_points_bound(rule_of(w, points_per_face), x));
}

WallFactorAt MeshGeometry::wall_factor(const Kernel& unit_kernel, const Vec3& x) const {
  const TriangleMesh& m = lattice_.mesh();
  const MeshWallFactor f =
      mesh_wall_factor(unit_kernel, m.vertices, m.triangles, lattice_.fluid_inside(), x);
  return {f.gamma, f.one_minus_gamma, f.grad_gamma};
}

void MeshGeometry::references(const Kernel& unit_kernel, std::span<const Field> unit_fields,
                              Operator op, const Vec3& x, ReferenceRequest request, Scalar gamma,
                              std::span<ReferenceSet> out) const {
  const TriangleMesh& m = lattice_.mesh();
  const bool inside = lattice_.fluid_inside();
  for (std::size_t c = 0; c < unit_fields.size(); ++c) {
    const Field& f = unit_fields[c];
    ReferenceSet& r = out[c];
    r = {};
    if (request.fluid)
      r.fluid = mesh_fluid_reference(unit_kernel, f, op, m.vertices, m.triangles, inside, x);
    if (request.boundary)
      r.boundary = mesh_boundary_reference(unit_kernel, f, op, m.vertices, m.triangles, inside, x);
    if (request.smoothed) {
      // grad phi is constant for an affine field: int W grad phi = g gamma.
      if (const auto* affine = std::get_if<AffineField>(&f))
        r.smoothed = ReferenceValue{Vec3(affine->g) * gamma, 0.0};
      else
        r.smoothed = mesh_smoothed_reference(unit_kernel, f, m.vertices, m.triangles, inside, x);
    }
  }
}

}  // namespace sphbim::detail
