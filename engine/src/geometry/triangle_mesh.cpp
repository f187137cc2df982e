#include "geometry/triangle_mesh.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <sstream>
#include <utility>

#include "geometry/solid_angle.hpp"

namespace sphbim::detail {
namespace {

std::string indexed(const std::string& key, const char* what, std::size_t i) {
  return key + "." + what + "[" + std::to_string(i) + "]";
}

std::string number(Scalar v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

// --- 2D predicates on a projection, closed, with a distance tolerance eps ------------------

Scalar orient2d(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

// The signed area over the base's length is the distance of c from the line ab: snap within eps.
int side2d(const Vec2& a, const Vec2& b, const Vec2& c, Scalar eps) {
  const Scalar d = orient2d(a, b, c);
  const Scalar scale = eps * std::max((b - a).norm(), eps);
  return d > scale ? 1 : (d < -scale ? -1 : 0);
}

bool segments_meet_2d(const Vec2& p1, const Vec2& p2, const Vec2& q1, const Vec2& q2, Scalar eps) {
  const int d1 = side2d(q1, q2, p1, eps), d2 = side2d(q1, q2, p2, eps);
  const int d3 = side2d(p1, p2, q1, eps), d4 = side2d(p1, p2, q2, eps);
  if (d1 * d2 > 0 || d3 * d4 > 0) return false;
  if (d1 != 0 || d2 != 0 || d3 != 0 || d4 != 0) return true;
  // Collinear: the intervals along the longer direction must overlap.
  const Vec2 u = (p2 - p1).squaredNorm() >= (q2 - q1).squaredNorm() ? Vec2(p2 - p1) : Vec2(q2 - q1);
  if (u.squaredNorm() == 0) return (p1 - q1).norm() <= eps;
  const Vec2 e = u.normalized();
  const Scalar a0 = std::min(e.dot(p1), e.dot(p2)), a1 = std::max(e.dot(p1), e.dot(p2));
  const Scalar b0 = std::min(e.dot(q1), e.dot(q2)), b1 = std::max(e.dot(q1), e.dot(q2));
  return a0 <= b1 + eps && b0 <= a1 + eps;
}

bool point_in_triangle_2d(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c, Scalar eps) {
  const int s = orient2d(a, b, c) > 0 ? 1 : -1;
  return s * side2d(a, b, p, eps) >= 0 && s * side2d(b, c, p, eps) >= 0 &&
         s * side2d(c, a, p, eps) >= 0;
}

// Drops the normal's largest coordinate: the projection that keeps the triangle's area largest.
Vec2 project(const Vec3& v, int drop) {
  return drop == 0 ? Vec2(v.y(), v.z()) : (drop == 1 ? Vec2(v.z(), v.x()) : Vec2(v.x(), v.y()));
}

int dominant_axis(const Vec3& n) {
  const Vec3 m = n.cwiseAbs();
  return m.x() >= m.y() && m.x() >= m.z() ? 0 : (m.y() >= m.z() ? 1 : 2);
}

bool coplanar_triangles_meet(const std::array<Vec3, 3>& a, const std::array<Vec3, 3>& b,
                             const Vec3& n, Scalar eps) {
  const int drop = dominant_axis(n);
  std::array<Vec2, 3> p, q;
  for (int i = 0; i < 3; ++i) p[i] = project(a[i], drop), q[i] = project(b[i], drop);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (segments_meet_2d(p[i], p[(i + 1) % 3], q[j], q[(j + 1) % 3], eps)) return true;
  return point_in_triangle_2d(p[0], q[0], q[1], q[2], eps) ||
         point_in_triangle_2d(q[0], p[0], p[1], p[2], eps);
}

Vec3 unit_normal(const std::array<Vec3, 3>& t) {
  return (t[1] - t[0]).cross(t[2] - t[0]).normalized();
}

// Signed distances of `points` from the plane (n, origin), snapped to 0 within eps.
template <std::size_t N>
std::array<Scalar, N> plane_distances(const std::array<Vec3, N>& points, const Vec3& n,
                                      const Vec3& origin, Scalar eps) {
  std::array<Scalar, N> d;
  for (std::size_t i = 0; i < N; ++i) {
    d[i] = n.dot(points[i] - origin);
    if (std::abs(d[i]) <= eps) d[i] = 0;
  }
  return d;
}

bool all_one_side(const std::array<Scalar, 3>& d) {
  return (d[0] > 0 && d[1] > 0 && d[2] > 0) || (d[0] < 0 && d[1] < 0 && d[2] < 0);
}

bool all_zero(const std::array<Scalar, 3>& d) {
  return d[0] == 0 && d[1] == 0 && d[2] == 0;
}

// The interval that triangle t, cut by the other's plane (distances d), covers along `axis`.
std::pair<Scalar, Scalar> cut_interval(const std::array<Vec3, 3>& t, const std::array<Scalar, 3>& d,
                                       const Vec3& axis) {
  Scalar lo = std::numeric_limits<Scalar>::infinity(), hi = -lo;
  auto add = [&](const Vec3& x) { lo = std::min(lo, axis.dot(x)), hi = std::max(hi, axis.dot(x)); };
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    if (d[i] == 0) add(t[i]);
    if (d[i] * d[j] < 0) add(t[i] + (t[j] - t[i]) * (d[i] / (d[i] - d[j])));
  }
  return {lo, hi};
}

// Segment pq against triangle t, touching included.
bool segment_meets_triangle(const Vec3& p, const Vec3& q, const std::array<Vec3, 3>& t,
                            Scalar eps) {
  // Disjoint boxes first: around a fan's centre nearly every pair shares its vertex, and this
  // rejects them at the cost of a few comparisons.
  const Vec3 t_lo = t[0].cwiseMin(t[1]).cwiseMin(t[2]), t_hi = t[0].cwiseMax(t[1]).cwiseMax(t[2]);
  if ((p.cwiseMin(q).array() > t_hi.array() + eps).any() ||
      (p.cwiseMax(q).array() < t_lo.array() - eps).any())
    return false;
  const Vec3 n = unit_normal(t);
  const auto d = plane_distances<2>({p, q}, n, t[0], eps);
  if (d[0] * d[1] > 0) return false;
  const int drop = dominant_axis(n);
  const Vec2 a = project(t[0], drop), b = project(t[1], drop), c = project(t[2], drop);
  if (d[0] == 0 && d[1] == 0) {
    const Vec2 p2 = project(p, drop), q2 = project(q, drop);
    return segments_meet_2d(p2, q2, a, b, eps) || segments_meet_2d(p2, q2, b, c, eps) ||
           segments_meet_2d(p2, q2, c, a, eps) || point_in_triangle_2d(p2, a, b, c, eps);
  }
  const Vec3 x = d[0] == 0 ? p : (d[1] == 0 ? q : Vec3(p + (q - p) * (d[0] / (d[0] - d[1]))));
  return point_in_triangle_2d(project(x, drop), a, b, c, eps);
}

// --- the mesh's triangles as a pair test, with their shared vertices ------------------------

std::array<Vec3, 3> corners(const TriangleMesh& mesh, int t) {
  const auto& f = mesh.triangles[t];
  return {mesh.vertices[f[0]], mesh.vertices[f[1]], mesh.vertices[f[2]]};
}

// Rotates f so that its vertex at position k comes first, keeping the orientation.
std::array<int, 3> rotated(const std::array<int, 3>& f, int k) {
  return {f[k], f[(k + 1) % 3], f[(k + 2) % 3]};
}

int position(const std::array<int, 3>& f, int v) {
  for (int k = 0; k < 3; ++k)
    if (f[k] == v) return k;
  return -1;
}

// Whether triangles s and t meet other than along what they share.
bool mesh_triangles_meet(const TriangleMesh& mesh, int s, int t, Scalar eps) {
  const auto& fs = mesh.triangles[s];
  const auto& ft = mesh.triangles[t];
  int shared = 0, first = -1;
  for (int k = 0; k < 3; ++k)
    if (position(ft, fs[k]) >= 0) ++shared, first = first < 0 ? k : first;
  const auto& v = mesh.vertices;
  if (shared == 0) return triangles_intersect(corners(mesh, s), corners(mesh, t), eps);
  if (shared == 1) {
    // Two triangles through one vertex meet elsewhere only if an opposite edge meets the other.
    const auto a = rotated(fs, first);
    const auto b = rotated(ft, position(ft, fs[first]));
    return segment_meets_triangle(v[a[1]], v[a[2]], corners(mesh, t), eps) ||
           segment_meets_triangle(v[b[1]], v[b[2]], corners(mesh, s), eps);
  }
  // Sharing an edge: they overlap only folded flat onto each other, the opposite vertices
  // in one plane on the same side of the edge.
  int opposite_s = 0, opposite_t = 0;
  for (int k = 0; k < 3; ++k) {
    if (position(ft, fs[k]) < 0) opposite_s = fs[k];
    if (position(fs, ft[k]) < 0) opposite_t = ft[k];
  }
  int u = -1, w = -1;
  for (int k = 0; k < 3; ++k)
    if (fs[k] != opposite_s) (u < 0 ? u : w) = fs[k];
  const Vec3 n = unit_normal(corners(mesh, s));
  if (std::abs(n.dot(v[opposite_t] - v[u])) > eps) return false;
  const Vec3 edge = v[w] - v[u];
  return edge.cross(v[opposite_s] - v[u]).dot(n) * edge.cross(v[opposite_t] - v[u]).dot(n) > 0;
}

// --- the checks, one function each, in check_mesh's order ------------------------------------

void check_vertices(const TriangleMesh& mesh, const std::string& key, Scalar max_coordinate) {
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Vec3& p = mesh.vertices[i];
    if (!p.allFinite()) throw InvalidScene(indexed(key, "vertices", i), "is not finite");
    if (p.cwiseAbs().maxCoeff() > max_coordinate)
      throw InvalidScene(indexed(key, "vertices", i),
                         "has a coordinate of magnitude " + number(p.cwiseAbs().maxCoeff()) +
                             ", above the limit " + number(max_coordinate));
  }
}

void check_count_and_indices(const TriangleMesh& mesh, const std::string& key) {
  if (mesh.triangles.size() < 4)
    throw InvalidScene(key + ".triangles", "has " + std::to_string(mesh.triangles.size()) +
                                               " triangles; a closed mesh needs at least 4");
  const auto n = static_cast<std::int64_t>(mesh.vertices.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int v : mesh.triangles[t])
      if (v < 0 || v >= n)
        throw InvalidScene(indexed(key, "triangles", t), "vertex index " + std::to_string(v) +
                                                             " is out of range (the mesh has " +
                                                             std::to_string(n) + " vertices)");
}

void check_degenerate(const TriangleMesh& mesh, const std::string& key) {
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& f = mesh.triangles[t];
    if (f[0] == f[1] || f[1] == f[2] || f[2] == f[0])
      throw InvalidScene(indexed(key, "triangles", t),
                         "is degenerate: a vertex index appears twice");
    const auto c = corners(mesh, static_cast<int>(t));
    const Scalar longest = std::max(
        {(c[1] - c[0]).squaredNorm(), (c[2] - c[1]).squaredNorm(), (c[0] - c[2]).squaredNorm()});
    const Scalar area = 0.5 * (c[1] - c[0]).cross(c[2] - c[0]).norm();
    if (!(area > 1e-12 * longest))
      throw InvalidScene(indexed(key, "triangles", t), "is degenerate: area " + number(area) +
                                                           " against a longest edge of " +
                                                           number(std::sqrt(longest)));
  }
}

void check_repeats(const TriangleMesh& mesh, const std::string& key) {
  std::vector<std::pair<std::array<int, 3>, int>> sorted;
  sorted.reserve(mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    auto f = mesh.triangles[t];
    std::sort(f.begin(), f.end());
    sorted.emplace_back(f, static_cast<int>(t));
  }
  std::sort(sorted.begin(), sorted.end());
  // Of all repeats, the one with the lowest later index, reported against its first copy.
  std::optional<std::pair<int, int>> worst;
  for (std::size_t i = 1; i < sorted.size(); ++i) {
    if (sorted[i].first != sorted[i - 1].first) continue;
    std::size_t first = i - 1;
    while (first > 0 && sorted[first - 1].first == sorted[i].first) --first;
    if (!worst || sorted[i].second < worst->first) worst = {sorted[i].second, sorted[first].second};
  }
  if (worst)
    throw InvalidScene(indexed(key, "triangles", worst->first),
                       "repeats " + indexed(key, "triangles", worst->second));
}

struct EdgeUse {
  int lo, hi, triangle;
  bool forward;  // traversed lo -> hi
  auto operator<=>(const EdgeUse&) const = default;
};

// Every triangle's three edges, grouped: uses[group[3 t + k]] is the first use of edge k of t
// (from vertex k to k + 1), count[3 t + k] the number of uses.
struct EdgeTable {
  std::vector<EdgeUse> uses;
  std::vector<int> group, count;
};

EdgeTable edge_table(const TriangleMesh& mesh) {
  EdgeTable e;
  const std::size_t n = mesh.triangles.size();
  e.uses.reserve(3 * n);
  for (std::size_t t = 0; t < n; ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.triangles[t][k], b = mesh.triangles[t][(k + 1) % 3];
      e.uses.push_back({std::min(a, b), std::max(a, b), static_cast<int>(t), a < b});
    }
  std::vector<EdgeUse> sorted = e.uses;
  std::sort(sorted.begin(), sorted.end());
  e.group.assign(3 * n, 0);
  e.count.assign(3 * n, 0);
  for (std::size_t i = 0; i < sorted.size();) {
    std::size_t j = i;
    while (j < sorted.size() && sorted[j].lo == sorted[i].lo && sorted[j].hi == sorted[i].hi) ++j;
    for (std::size_t m = i; m < j; ++m) {
      const auto& u = sorted[m];
      const int slot =
          3 * u.triangle + position(mesh.triangles[u.triangle], u.forward ? u.lo : u.hi);
      e.group[slot] = static_cast<int>(i);
      e.count[slot] = static_cast<int>(j - i);
    }
    i = j;
  }
  e.uses = std::move(sorted);
  return e;
}

std::string edge_name(const EdgeUse& u) {
  return "edge (" + std::to_string(u.lo) + ", " + std::to_string(u.hi) + ")";
}

void check_manifold(const EdgeTable& e, const std::string& key) {
  for (std::size_t slot = 0; slot < e.count.size(); ++slot) {
    if (e.count[slot] == 2) continue;
    const EdgeUse& first = e.uses[e.group[slot]];
    const std::string here = indexed(key, "triangles", slot / 3);
    if (e.count[slot] == 1)
      throw InvalidScene(
          here, edge_name(first) + " belongs to no other triangle: the mesh is open there");
    std::string list;
    for (int m = 0; m < e.count[slot]; ++m)
      list += (m ? ", " : "") + indexed(key, "triangles", e.uses[e.group[slot] + m].triangle);
    throw InvalidScene(here, edge_name(first) + " is shared by " + std::to_string(e.count[slot]) +
                                 " triangles (" + list +
                                 "); a closed surface shares each edge between two");
  }
}

void check_orientation(const TriangleMesh& mesh, const EdgeTable& e, const std::string& key) {
  int worst = -1, worst_count = 0, worst_neighbour = -1;
  EdgeUse worst_edge{};
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    int conflicts = 0, neighbour = -1;
    EdgeUse edge{};
    for (int k = 0; k < 3; ++k) {
      const int slot = static_cast<int>(3 * t) + k;
      const EdgeUse& a = e.uses[e.group[slot]];
      const EdgeUse& b = e.uses[e.group[slot] + 1];
      if (a.forward != b.forward) continue;
      ++conflicts;
      if (neighbour < 0) {
        neighbour = a.triangle == static_cast<int>(t) ? b.triangle : a.triangle;
        edge = a;
      }
    }
    if (conflicts > worst_count) {
      worst = static_cast<int>(t);
      worst_count = conflicts;
      worst_neighbour = neighbour;
      worst_edge = edge;
    }
  }
  if (worst >= 0)
    throw InvalidScene(indexed(key, "triangles", worst),
                       "traverses " + edge_name(worst_edge) + " in the same direction as " +
                           indexed(key, "triangles", worst_neighbour) +
                           ": their orientations disagree (one is flipped)");
}

// The triangles' boxes, widened by eps so that touching triangles share a cell.
struct Boxes {
  std::vector<Vec3> lo, hi;
  Vec3 all_lo, all_hi;
  Scalar mean_extent = 0;
};

Boxes triangle_boxes(const TriangleMesh& mesh, Scalar eps) {
  const std::size_t n = mesh.triangles.size();
  Boxes b{std::vector<Vec3>(n), std::vector<Vec3>(n),
          Vec3::Constant(std::numeric_limits<Scalar>::infinity()),
          Vec3::Constant(-std::numeric_limits<Scalar>::infinity()), 0};
  for (std::size_t t = 0; t < n; ++t) {
    const auto c = corners(mesh, static_cast<int>(t));
    b.lo[t] = c[0].cwiseMin(c[1]).cwiseMin(c[2]) - Vec3::Constant(eps);
    b.hi[t] = c[0].cwiseMax(c[1]).cwiseMax(c[2]) + Vec3::Constant(eps);
    b.all_lo = b.all_lo.cwiseMin(b.lo[t]);
    b.all_hi = b.all_hi.cwiseMax(b.hi[t]);
    b.mean_extent += (b.hi[t] - b.lo[t]).maxCoeff() / static_cast<Scalar>(n);
  }
  return b;
}

struct Grid {
  Vec3 origin;
  Scalar h;
  std::array<int, 3> dims = {1, 1, 1};

  std::array<int, 3> cell_of(const Vec3& x) const {
    std::array<int, 3> c;
    for (int k = 0; k < 3; ++k) {
      // NaN (inf / inf) and negatives go to cell 0 before any cast to int.
      const Scalar q = std::floor((x[k] - origin[k]) / h);
      c[k] = q >= 0 ? (q < dims[k] - 1 ? static_cast<int>(q) : dims[k] - 1) : 0;
    }
    return c;
  }
  std::size_t cells() const { return static_cast<std::size_t>(dims[0]) * dims[1] * dims[2]; }
  std::size_t linear(const std::array<int, 3>& c) const {
    return (static_cast<std::size_t>(c[2]) * dims[1] + c[1]) * dims[0] + c[0];
  }
};

// Cells about a triangle's size, at most about 2 n + 8 of them and 32 n + 1024 entries (long
// triangles over many cells coarsen the grid); one cell if the extent is not even finite.
Grid choose_grid(const Boxes& b) {
  const Scalar n = static_cast<Scalar>(b.lo.size());
  const Vec3 extent = b.all_hi - b.all_lo;
  Grid g{b.all_lo, std::max(b.mean_extent, extent.maxCoeff() * 1e-6)};
  const bool finite = extent.allFinite() && std::isfinite(g.h) && g.h > 0;
  for (int attempt = 0; finite && attempt < 400; ++attempt) {
    Scalar cells = 1;
    for (int k = 0; k < 3; ++k) cells *= std::max(1.0, std::ceil(extent[k] / g.h));
    if (cells > 2.0 * n + 8.0) {
      g.h *= 1.25;
      continue;
    }
    for (int k = 0; k < 3; ++k)
      g.dims[k] = static_cast<int>(std::max(1.0, std::ceil(extent[k] / g.h)));
    Scalar entries = 0;
    for (std::size_t t = 0; t < b.lo.size(); ++t) {
      const auto lo = g.cell_of(b.lo[t]), hi = g.cell_of(b.hi[t]);
      entries += Scalar(hi[0] - lo[0] + 1) * (hi[1] - lo[1] + 1) * (hi[2] - lo[2] + 1);
    }
    if (entries <= 32.0 * n + 1024.0) break;
    g.h *= 2;
    g.dims = {1, 1, 1};
  }
  return g;
}

// Each cell's triangles, ascending (a counting sort), and each triangle's range of cells.
struct Bins {
  std::vector<std::size_t> start;
  std::vector<int> entries;
  std::vector<std::array<int, 3>> cell_lo, cell_hi;
};

template <class F>
void for_cells(const std::array<int, 3>& lo, const std::array<int, 3>& hi, F f) {
  for (int z = lo[2]; z <= hi[2]; ++z)
    for (int y = lo[1]; y <= hi[1]; ++y)
      for (int x = lo[0]; x <= hi[0]; ++x) f(std::array<int, 3>{x, y, z});
}

Bins bin(const Grid& g, const Boxes& b) {
  const std::size_t n = b.lo.size();
  Bins bins{std::vector<std::size_t>(g.cells() + 1, 0),
            {},
            std::vector<std::array<int, 3>>(n),
            std::vector<std::array<int, 3>>(n)};
  for (std::size_t t = 0; t < n; ++t) {
    bins.cell_lo[t] = g.cell_of(b.lo[t]);
    bins.cell_hi[t] = g.cell_of(b.hi[t]);
    for_cells(bins.cell_lo[t], bins.cell_hi[t],
              [&](const auto& c) { ++bins.start[g.linear(c) + 1]; });
  }
  for (std::size_t c = 0; c < g.cells(); ++c) bins.start[c + 1] += bins.start[c];
  bins.entries.resize(bins.start.back());
  std::vector<std::size_t> fill(bins.start.begin(), bins.start.end() - 1);
  for (std::size_t t = 0; t < n; ++t)
    for_cells(bins.cell_lo[t], bins.cell_hi[t],
              [&](const auto& c) { bins.entries[fill[g.linear(c)]++] = static_cast<int>(t); });
  return bins;
}

// 1. the boxes, 2. a grid about their size, 3. the triangles binned, 4. each pair of boxes
// sharing a cell tested once, in the lowest cell of their common range: the lowest
// intersecting pair is reported.
void check_self_intersection(const TriangleMesh& mesh, const std::string& key, Scalar eps) {
  const Boxes boxes = triangle_boxes(mesh, eps);
  const Grid grid = choose_grid(boxes);
  const Bins bins = bin(grid, boxes);
  std::optional<std::pair<int, int>> first;
  for_cells({0, 0, 0}, {grid.dims[0] - 1, grid.dims[1] - 1, grid.dims[2] - 1}, [&](const auto& c) {
    const std::size_t cell = grid.linear(c);
    for (std::size_t i = bins.start[cell]; i < bins.start[cell + 1]; ++i)
      for (std::size_t j = i + 1; j < bins.start[cell + 1]; ++j) {
        const int s = bins.entries[i], t = bins.entries[j];
        bool lowest = true;
        for (int k = 0; k < 3; ++k)
          lowest = lowest && std::max(bins.cell_lo[s][k], bins.cell_lo[t][k]) == c[k];
        if (!lowest || (first && std::make_pair(s, t) > *first)) continue;
        if ((boxes.lo[s].array() > boxes.hi[t].array()).any() ||
            (boxes.lo[t].array() > boxes.hi[s].array()).any())
          continue;
        if (mesh_triangles_meet(mesh, s, t, eps)) first = {s, t};
      }
  });
  if (first)
    throw InvalidScene(indexed(key, "triangles", first->first),
                       "intersects " + indexed(key, "triangles", first->second));
}

}  // namespace

bool triangles_intersect(const std::array<Vec3, 3>& a, const std::array<Vec3, 3>& b, Scalar eps) {
  const Vec3 na = unit_normal(a), nb = unit_normal(b);
  const auto da = plane_distances<3>(a, nb, b[0], eps);
  if (all_one_side(da)) return false;
  const auto db = plane_distances<3>(b, na, a[0], eps);
  if (all_one_side(db)) return false;
  const Vec3 line = na.cross(nb);
  // Coplanar within eps (either way round, the tolerance may see one and not the other).
  if (all_zero(da) || all_zero(db) || line.norm() <= 1e-14)
    return coplanar_triangles_meet(a, b, na, eps);
  const Vec3 axis = line.normalized();
  const auto [a0, a1] = cut_interval(a, da, axis);
  const auto [b0, b1] = cut_interval(b, db, axis);
  return a0 <= b1 + eps && b0 <= a1 + eps;
}

void check_mesh(const TriangleMesh& mesh, const std::string& key, Scalar max_coordinate) {
  check_vertices(mesh, key, max_coordinate);
  check_count_and_indices(mesh, key);
  check_degenerate(mesh, key);
  check_repeats(mesh, key);
  const EdgeTable edges = edge_table(mesh);
  check_manifold(edges, key);
  check_orientation(mesh, edges, key);
  // Tolerances on the mesh's scale: its largest extent.
  Vec3 lo = mesh.vertices[mesh.triangles[0][0]], hi = lo;
  for (const auto& f : mesh.triangles)
    for (int v : f) lo = lo.cwiseMin(mesh.vertices[v]), hi = hi.cwiseMax(mesh.vertices[v]);
  const Scalar size = (hi - lo).maxCoeff();
  check_self_intersection(mesh, key, 1e-10 * size);
  const Scalar volume = enclosed_volume(mesh);
  if (!(volume > 1e-12 * size * size * size))
    throw InvalidScene(key + ".triangles",
                       "enclose a signed volume of " + number(volume) +
                           "; triangles must be counter-clockwise seen from outside (right-hand "
                           "normals pointing out) and enclose a volume");
}

Scalar enclosed_volume(const TriangleMesh& mesh) {
  // About the first vertex rather than the origin: the same sum, without the cancellation of
  // large terms for a mesh far from the origin.
  if (mesh.vertices.empty()) return 0;
  const Vec3 o = mesh.vertices[0];
  Scalar sum = 0, compensation = 0;
  for (const auto& f : mesh.triangles) {
    const Vec3 a = mesh.vertices[f[0]] - o, b = mesh.vertices[f[1]] - o,
               c = mesh.vertices[f[2]] - o;
    // Kahan summation: a fine sphere's volume is a long sum of small terms of one sign.
    const Scalar y = a.dot(b.cross(c)) / 6.0 - compensation;
    const Scalar s = sum + y;
    compensation = (s - sum) - y;
    sum = s;
  }
  return sum;
}

Scalar winding_number(std::span<const Vec3> vertices, std::span<const std::array<int, 3>> triangles,
                      const Vec3& p) {
  Scalar sum = 0;
  for (const auto& f : triangles)
    sum += triangle_solid_angle(vertices[f[0]], vertices[f[1]], vertices[f[2]], p);
  return sum / (4.0 * kPi);
}

Scalar winding_number(const TriangleMesh& mesh, const Vec3& p) {
  return winding_number(mesh.vertices, mesh.triangles, p);
}

bool inside(const TriangleMesh& mesh, const Vec3& p) {
  return winding_number(mesh, p) > 0.5;
}

Scalar max_linear_over_fluid(std::span<const Vec3> vertices,
                             std::span<const std::array<int, 3>> triangles, bool fluid_inside,
                             const Vec3& x, const Vec3& k, Scalar radius) {
  const Scalar k_norm = k.norm();
  const Scalar ball_top = k.dot(x) + k_norm * radius;
  if (!(k_norm > 0.0)) return ball_top;
  const Vec3 top = x + (radius / k_norm) * k;
  // A top on the mesh (winding near 1/2) may go either way: a triangle within the ball holds
  // it, and that triangle's bound is at least the top's value.
  const Scalar winding = winding_number(vertices, triangles, top);
  if (fluid_inside ? winding > 0.5 : winding < 0.5) return ball_top;
  Scalar best = -std::numeric_limits<Scalar>::infinity();
  for (const auto& t : triangles) {
    const Vec3 &a = vertices[t[0]], &b = vertices[t[1]], &c = vertices[t[2]];
    if ((closest_point_on_triangle(a, b, c, x) - x).squaredNorm() > radius * radius) continue;
    const Vec3 normal = (b - a).cross(c - a);
    const Scalar area2 = normal.norm();
    if (area2 == 0.0) continue;
    const Vec3 n = normal / area2;
    const Scalar h = (a - x).dot(n);
    const Scalar rho = std::sqrt(std::max(0.0, (radius - h) * (radius + h)));
    const Vec3 k_in_plane = k - k.dot(n) * n;
    const Scalar disc = k.dot(x + h * n) + rho * k_in_plane.norm();
    best = std::max(best, std::min(std::max({k.dot(a), k.dot(b), k.dot(c)}), disc));
  }
  // No triangle within the ball and no top in the fluid: the ball holds no fluid but x.
  return best == -std::numeric_limits<Scalar>::infinity() ? ball_top : std::min(best, ball_top);
}

Vec3 closest_point_on_triangle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& p) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const Scalar d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const Scalar d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const Scalar vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Vec3 cp = p - c;
  const Scalar d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const Scalar vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const Scalar va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const Scalar denominator = 1.0 / (va + vb + vc);
  return a + ab * (vb * denominator) + ac * (vc * denominator);
}

Scalar distance_to_mesh(const TriangleMesh& mesh, const Vec3& p) {
  Scalar best = std::numeric_limits<Scalar>::infinity();
  for (const auto& f : mesh.triangles) {
    const Vec3 q =
        closest_point_on_triangle(mesh.vertices[f[0]], mesh.vertices[f[1]], mesh.vertices[f[2]], p);
    best = std::min(best, (q - p).squaredNorm());
  }
  return std::sqrt(best);
}

}  // namespace sphbim::detail
