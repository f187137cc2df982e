#include "geometry/mesh_generators.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>

#include "sphbim/mesh_wall.hpp"

namespace sphbim::detail {
namespace {

void require(bool ok, const std::string& argument, const std::string& message) {
  if (!ok) throw std::invalid_argument(argument + ": " + message);
}

Scalar cross2(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

// Closed segment intersection (touching counts), exact up to the rounding of cross2.
bool segments_touch(const Vec2& p1, const Vec2& p2, const Vec2& q1, const Vec2& q2) {
  const Scalar d1 = cross2(q1, q2, p1), d2 = cross2(q1, q2, p2);
  const Scalar d3 = cross2(p1, p2, q1), d4 = cross2(p1, p2, q2);
  if ((d1 > 0 && d2 > 0) || (d1 < 0 && d2 < 0) || (d3 > 0 && d4 > 0) || (d3 < 0 && d4 < 0))
    return false;
  if (d1 != 0 || d2 != 0 || d3 != 0 || d4 != 0) return true;
  // Collinear: overlapping boxes.
  return std::max(std::min(p1.x(), p2.x()), std::min(q1.x(), q2.x())) <=
             std::min(std::max(p1.x(), p2.x()), std::max(q1.x(), q2.x())) &&
         std::max(std::min(p1.y(), p2.y()), std::min(q1.y(), q2.y())) <=
             std::min(std::max(p1.y(), p2.y()), std::max(q1.y(), q2.y()));
}

// The vertices of a simple counter-clockwise polygon, refused otherwise.
void check_polygon(const std::vector<Vec2>& polygon) {
  const int n = static_cast<int>(polygon.size());
  require(n >= 3, "polygon", "needs at least 3 vertices, has " + std::to_string(n));
  Scalar twice_area = 0;
  for (int i = 0; i < n; ++i) {
    require(polygon[i].allFinite(), "polygon", "vertex " + std::to_string(i) + " is not finite");
    const Vec2& a = polygon[i];
    const Vec2& b = polygon[(i + 1) % n];
    const Vec2& c = polygon[(i + 2) % n];
    require(cross2(a, b, c) != 0, "polygon",
            "vertices " + std::to_string(i) + ", " + std::to_string((i + 1) % n) + " and " +
                std::to_string((i + 2) % n) + " are collinear or repeated");
    twice_area += a.x() * b.y() - b.x() * a.y();
  }
  require(twice_area > 0, "polygon", "must be counter-clockwise (its signed area is not positive)");
  for (int i = 0; i < n; ++i)
    for (int j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through the closing edge
      require(!segments_touch(polygon[i], polygon[i + 1], polygon[j], polygon[(j + 1) % n]),
              "polygon",
              "is not simple: edges " + std::to_string(i) + " and " + std::to_string(j) + " meet");
    }
}

// The side wall between rings lo (at one end) and hi: ring vertex i to i + 1 on the polygon,
// its outward normal to the right of the counter-clockwise direction.
void add_sides(std::vector<std::array<int, 3>>& triangles, int n, int lo, int hi) {
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    triangles.push_back({lo + i, lo + j, hi + j});
    triangles.push_back({lo + i, hi + j, hi + i});
  }
}

}  // namespace

TriangleMesh mesh_box(const Vec3& lo, const Vec3& hi) {
  require(lo.allFinite(), "lo", "is not finite");
  require(hi.allFinite(), "hi", "is not finite");
  require((lo.array() < hi.array()).all(), "hi", "must exceed lo in every coordinate");
  TriangleMesh mesh;
  // Corner i + 2 j + 4 k is (x_i, y_j, z_k).
  for (int c = 0; c < 8; ++c)
    mesh.vertices.emplace_back(c & 1 ? hi.x() : lo.x(), c & 2 ? hi.y() : lo.y(),
                               c & 4 ? hi.z() : lo.z());
  const Vec3 centre = 0.5 * (lo + hi);
  // Faces -x, +x, -y, +y, -z, +z, two triangles each; a quad's corners go round the face.
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int b = 1 << ((axis + 1) % 3), c = 1 << ((axis + 2) % 3), a = side << axis;
      const std::array<int, 4> q = {a, a + b, a + b + c, a + c};
      for (const std::array<int, 3>& f :
           {std::array<int, 3>{q[0], q[1], q[2]}, std::array<int, 3>{q[0], q[2], q[3]}}) {
        const Vec3 &p0 = mesh.vertices[f[0]], &p1 = mesh.vertices[f[1]], &p2 = mesh.vertices[f[2]];
        const bool outward = (p1 - p0).cross(p2 - p0).dot(p0 - centre) > 0;
        mesh.triangles.push_back(outward ? f : std::array<int, 3>{f[0], f[2], f[1]});
      }
    }
  return mesh;
}

std::vector<std::array<int, 3>> triangulate_polygon(const std::vector<Vec2>& polygon) {
  std::vector<int> remaining(polygon.size());
  for (std::size_t i = 0; i < polygon.size(); ++i) remaining[i] = static_cast<int>(i);
  std::vector<std::array<int, 3>> triangles;
  while (remaining.size() > 3) {
    const std::size_t m = remaining.size();
    bool clipped = false;
    for (std::size_t i = 0; i < m && !clipped; ++i) {
      const int p = remaining[(i + m - 1) % m], v = remaining[i], q = remaining[(i + 1) % m];
      const Vec2 &a = polygon[p], &b = polygon[v], &c = polygon[q];
      if (cross2(a, b, c) <= 0) continue;  // reflex or flat: not an ear
      bool empty = true;
      for (int w : remaining) {
        if (w == p || w == v || w == q) continue;
        const Vec2& x = polygon[w];
        // Closed: a vertex on the ear's diagonal would make it cross the polygon.
        if (cross2(a, b, x) >= 0 && cross2(b, c, x) >= 0 && cross2(c, a, x) >= 0) empty = false;
        if (!empty) break;
      }
      if (!empty) continue;
      triangles.push_back({p, v, q});
      remaining.erase(remaining.begin() + static_cast<std::ptrdiff_t>(i));
      clipped = true;
    }
    require(clipped, "polygon", "could not be triangulated (is it simple?)");
  }
  triangles.push_back({remaining[0], remaining[1], remaining[2]});
  return triangles;
}

TriangleMesh mesh_prism(const std::vector<Vec2>& polygon, Scalar z0, Scalar z1) {
  check_polygon(polygon);
  require(std::isfinite(z0), "z0", "is not finite");
  require(std::isfinite(z1) && z1 > z0, "z1", "must be finite and exceed z0");
  const int n = static_cast<int>(polygon.size());
  TriangleMesh mesh;
  for (Scalar z : {z0, z1})
    for (const Vec2& p : polygon) mesh.vertices.emplace_back(p.x(), p.y(), z);
  for (const auto& t : triangulate_polygon(polygon)) {
    mesh.triangles.push_back({t[0], t[2], t[1]});  // the bottom faces -z: clockwise from above
    mesh.triangles.push_back({n + t[0], n + t[1], n + t[2]});
  }
  add_sides(mesh.triangles, n, 0, n);
  return mesh;
}

TriangleMesh mesh_cylinder(Scalar radius, Scalar height, int segments) {
  require(std::isfinite(radius) && radius > 0, "radius", "must be finite and positive");
  require(std::isfinite(height) && height > 0, "height", "must be finite and positive");
  require(segments >= 3 && segments <= 1000000, "segments", "must be in [3, 1000000]");
  const int s = segments;
  TriangleMesh mesh;
  for (Scalar z : {0.0, height})
    for (int i = 0; i < s; ++i) {
      const Scalar theta = 2.0 * kPi * i / s;
      mesh.vertices.emplace_back(radius * std::cos(theta), radius * std::sin(theta), z);
    }
  mesh.vertices.emplace_back(0, 0, 0);
  mesh.vertices.emplace_back(0, 0, height);
  for (int i = 0; i < s; ++i) {
    const int j = (i + 1) % s;
    mesh.triangles.push_back({2 * s, j, i});
    mesh.triangles.push_back({2 * s + 1, s + i, s + j});
  }
  add_sides(mesh.triangles, s, 0, s);
  return mesh;
}

TriangleMesh mesh_sphere(Scalar radius, int subdivisions) {
  require(std::isfinite(radius) && radius > 0, "radius", "must be finite and positive");
  require(subdivisions >= 0 && subdivisions <= 8, "subdivisions", "must be in [0, 8]");
  const Scalar t = (1.0 + std::sqrt(5.0)) / 2.0;
  TriangleMesh mesh;
  mesh.vertices = {Vec3(-1, t, 0), Vec3(1, t, 0), Vec3(-1, -t, 0), Vec3(1, -t, 0),
                   Vec3(0, -1, t), Vec3(0, 1, t), Vec3(0, -1, -t), Vec3(0, 1, -t),
                   Vec3(t, 0, -1), Vec3(t, 0, 1), Vec3(-t, 0, -1), Vec3(-t, 0, 1)};
  mesh.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (auto& f : mesh.triangles) {  // outward, whatever the table's convention
    const Vec3 &a = mesh.vertices[f[0]], &b = mesh.vertices[f[1]], &c = mesh.vertices[f[2]];
    if ((b - a).cross(c - a).dot(a) < 0) std::swap(f[1], f[2]);
  }
  for (Vec3& v : mesh.vertices) v = radius * v.normalized();
  for (int level = 0; level < subdivisions; ++level) {
    std::map<std::pair<int, int>, int> midpoint;
    auto middle = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto [it, fresh] = midpoint.try_emplace(key, static_cast<int>(mesh.vertices.size()));
      if (fresh)
        mesh.vertices.push_back(radius * (mesh.vertices[a] + mesh.vertices[b]).normalized());
      return it->second;
    };
    std::vector<std::array<int, 3>> finer;
    finer.reserve(4 * mesh.triangles.size());
    for (const auto& f : mesh.triangles) {
      const int ab = middle(f[0], f[1]), bc = middle(f[1], f[2]), ca = middle(f[2], f[0]);
      finer.push_back({f[0], ab, ca});
      finer.push_back({f[1], bc, ab});
      finer.push_back({f[2], ca, bc});
      finer.push_back({ab, bc, ca});
    }
    mesh.triangles = std::move(finer);
  }
  return mesh;
}

}  // namespace sphbim::detail

namespace sphbim {
namespace {
MeshSpec spec_of(detail::TriangleMesh mesh, FluidSide fluid) {
  return {std::move(mesh.vertices), std::move(mesh.triangles), fluid};
}
}  // namespace

MeshSpec box_mesh(const Vec3& lo, const Vec3& hi, FluidSide fluid) {
  return spec_of(detail::mesh_box(lo, hi), fluid);
}
MeshSpec prism_mesh(const std::vector<Vec2>& polygon, Scalar z0, Scalar z1, FluidSide fluid) {
  return spec_of(detail::mesh_prism(polygon, z0, z1), fluid);
}
MeshSpec cylinder_mesh(Scalar radius, Scalar height, int segments, FluidSide fluid) {
  return spec_of(detail::mesh_cylinder(radius, height, segments), fluid);
}
MeshSpec sphere_mesh(Scalar radius, int subdivisions, FluidSide fluid) {
  return spec_of(detail::mesh_sphere(radius, subdivisions), fluid);
}
}  // namespace sphbim
