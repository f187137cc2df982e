#include "geometry/wall_geometry.hpp"

#include "geometry/mesh_geometry.hpp"
#include "geometry/plane_geometry.hpp"
#include "geometry/polygon_geometry.hpp"
#include "numerics/quadrature.hpp"

namespace sphbim::detail {

std::unique_ptr<WallGeometry> make_geometry(const Scene& s, bool plane_as_polygon) {
  if (const auto* p = std::get_if<PolygonSpec>(&s.wall)) {
    // In units of R: the vertices over R, validated there (the checks are scale free).
    std::vector<Vec2> vertices;
    for (const Vec2& v : p->vertices) vertices.push_back(v / s.kernel.R);
    return std::make_unique<PolygonGeometry>(p->closed
                                                 ? PolygonWall::closed(vertices, p->fluid, "wall")
                                                 : PolygonWall::open(vertices, "wall"));
  }
  if (const auto* m = std::get_if<MeshSpec>(&s.wall)) {
    TriangleMesh mesh{{}, m->triangles};
    mesh.vertices.reserve(m->vertices.size());
    for (const Vec3& v : m->vertices) mesh.vertices.push_back(v / s.kernel.R);
    check_mesh(mesh, "wall", kMaxCoordinateOverR);
    return std::make_unique<MeshGeometry>(std::move(mesh), m->fluid == FluidSide::inside);
  }
  if (plane_as_polygon && s.dimension == 2)
    return std::make_unique<PolygonGeometry>(PolygonGeometry::plane());
  return std::make_unique<PlaneGeometry>(s.dimension);
}

void update_face_layout(const Scene& s, FaceLayout& layout) {
  layout.w = 1.0 / s.faces.R_over_dl;
  layout.offset = s.faces.offset;
  layout.points_per_face = s.faces.points_per_face;
  if (layout.nodes.size() != static_cast<std::size_t>(s.faces.points_per_face)) {
    const GaussRule rule = gauss_legendre(s.faces.points_per_face);
    layout.nodes = rule.nodes;
    layout.weights = rule.weights;
  }
}

}  // namespace sphbim::detail
