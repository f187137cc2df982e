#include "geometry/mesh_lattice.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "numerics/triangle_rules.hpp"

namespace sphbim::detail {
namespace {

constexpr std::size_t kChunk = 512;

// a - b = x + y exactly (Knuth's two-difference).
void two_diff(Scalar a, Scalar b, Scalar& x, Scalar& y) {
  x = a - b;
  const Scalar b_virtual = a - x, a_virtual = x + b_virtual;
  y = (a - a_virtual) + (b_virtual - b);
}

// The exact sign of the sum of `terms`: Shewchuk's grow-expansion with zero elimination keeps a
// non-overlapping expansion of increasing magnitude, whose sign is that of its last component.
template <std::size_t N>
int exact_sign_of_sum(const std::array<Scalar, N>& terms) {
  std::array<Scalar, N> e{};
  std::size_t n = 0;
  for (const Scalar b : terms) {
    Scalar q = b;
    std::size_t m = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const Scalar s = q + e[i], b_virtual = s - q, a_virtual = s - b_virtual;
      const Scalar err = (q - a_virtual) + (e[i] - b_virtual);
      q = s;
      if (err != 0.0) e[m++] = err;
    }
    if (q != 0.0) e[m++] = q;
    n = m;
  }
  return n == 0 ? 0 : (e[n - 1] > 0.0 ? 1 : -1);
}

// The exact orientation where the filter cannot tell: each difference is two doubles, each
// product of two such four exact products of two doubles (fma gives the rounding error), 16
// terms in all. Kept out of line: the lines' loop rarely needs it.
[[gnu::noinline]] int orient2d_tail(const Vec3& u, const Vec3& v, Scalar px, Scalar py) {
  Scalar a[2], b[2], c[2], d[2];
  two_diff(v.x(), u.x(), a[0], a[1]);
  two_diff(py, u.y(), b[0], b[1]);
  two_diff(v.y(), u.y(), c[0], c[1]);
  two_diff(px, u.x(), d[0], d[1]);
  std::array<Scalar, 16> terms{};
  std::size_t n = 0;
  for (int p = 0; p < 2; ++p) {
    for (int q = 0; q < 2; ++q) {
      const Scalar ab = a[p] * b[q], cd = c[p] * d[q];
      terms[n++] = ab;
      terms[n++] = std::fma(a[p], b[q], -ab);
      terms[n++] = -cd;
      terms[n++] = -std::fma(c[p], d[q], -cd);
    }
  }
  return exact_sign_of_sum(terms);
}

// orient2d_exact, the filter inlined into the line's loop and the exact tail out of it.
inline int orient2d(const Vec3& u, const Vec3& v, Scalar px, Scalar py) {
  const Scalar left = (v.x() - u.x()) * (py - u.y()), right = (v.y() - u.y()) * (px - u.x());
  const Scalar det = left - right;
  // Shewchuk's first filter, (3 + 16 eps) eps (|left| + |right|), rounded up.
  const Scalar bound = 3.3306690738754730e-16 * (std::abs(left) + std::abs(right));
  if (det > bound) return 1;
  if (-det > bound) return -1;
  return orient2d_tail(u, v, px, py);
}

// The side of the line (X + e, Y + e^2), e -> 0+, against u -> v: the exact orientation, or
// when it vanishes the perturbation's, -dy e + dx e^2. `on_line` says the unperturbed point is
// on the edge's line. u and v must differ in (x, y).
int perturbed_side(const Vec3& u, const Vec3& v, Scalar X, Scalar Y, bool& on_line) {
  const int s = orient2d(u, v, X, Y);
  on_line = s == 0;
  if (s != 0) return s;
  if (v.y() != u.y()) return v.y() > u.y() ? -1 : 1;
  return v.x() > u.x() ? 1 : -1;
}

// The z of edge (u, v) at (X, Y), a point of its projection: a vertex's own z at a vertex,
// else interpolated along the longer projected extent.
Scalar z_on_edge(const Vec3& u, const Vec3& v, Scalar X, Scalar Y) {
  if (X == u.x() && Y == u.y()) return u.z();
  if (X == v.x() && Y == v.y()) return v.z();
  const Scalar dx = v.x() - u.x(), dy = v.y() - u.y();
  const Scalar t = std::abs(dx) >= std::abs(dy) ? (X - u.x()) / dx : (Y - u.y()) / dy;
  return u.z() + t * (v.z() - u.z());
}

bool in_edge_box(const Vec3& u, const Vec3& v, Scalar X, Scalar Y) {
  return X >= std::min(u.x(), v.x()) && X <= std::max(u.x(), v.x()) &&
         Y >= std::min(u.y(), v.y()) && Y <= std::max(u.y(), v.y());
}

// Appends [k0, k1] to a sorted list of disjoint intervals, merging it with a touching last one.
void append_interval(std::int64_t k0, std::int64_t k1, std::vector<std::int64_t>& out) {
  if (k0 > k1) return;
  if (!out.empty() && out.back() + 1 >= k0) {
    out.back() = std::max(out.back(), k1);
    return;
  }
  out.push_back(k0);
  out.push_back(k1);
}

}  // namespace

int orient2d_exact(const Vec3& u, const Vec3& v, Scalar px, Scalar py) {
  return orient2d(u, v, px, py);
}

MeshLattice::MeshLattice(TriangleMesh mesh, bool fluid_inside)
    : mesh_(std::move(mesh)), fluid_inside_(fluid_inside) {
  const auto& V = mesh_.vertices;
  triangles_.reserve(mesh_.triangles.size());
  for (const auto& f : mesh_.triangles) {
    Triangle t;
    t.v = f;
    const Vec3 &a = V[f[0]], &b = V[f[1]], &c = V[f[2]];
    t.x_lo = std::min({a.x(), b.x(), c.x()});
    t.x_hi = std::max({a.x(), b.x(), c.x()});
    t.y_lo = std::min({a.y(), b.y(), c.y()});
    t.y_hi = std::max({a.y(), b.y(), c.y()});
    t.z_lo = std::min({a.z(), b.z(), c.z()});
    t.z_hi = std::max({a.z(), b.z(), c.z()});
    t.orientation = orient2d(a, b, c.x(), c.y());
    t.normal = (b - a).cross(c - a);
    t.area = 0.5 * t.normal.norm();
    t.longest_edge = longest_edge(a, b, c);
    triangles_.push_back(t);
  }
  build_grid();
}

void MeshLattice::build_grid() {
  grid_x0_ = grid_y0_ = std::numeric_limits<Scalar>::infinity();
  grid_x1_ = grid_y1_ = -grid_x0_;
  Scalar extent = 0;
  for (const Triangle& t : triangles_) {
    grid_x0_ = std::min(grid_x0_, t.x_lo);
    grid_x1_ = std::max(grid_x1_, t.x_hi);
    grid_y0_ = std::min(grid_y0_, t.y_lo);
    grid_y1_ = std::max(grid_y1_, t.y_hi);
    extent += std::max(t.x_hi - t.x_lo, t.y_hi - t.y_lo);
  }
  // Cells about as large as a triangle's box (so a triangle lands in few cells) and about two
  // triangles per cell on average, at most 1024 per side.
  const Scalar width = grid_x1_ - grid_x0_, height = grid_y1_ - grid_y0_;
  const auto count = static_cast<Scalar>(triangles_.size());
  cell_ = std::max(0.5 * extent / count, std::sqrt(width * height / (0.5 * count)));
  cell_ = std::max({cell_, width / 1024.0, height / 1024.0});
  if (!(cell_ > 0.0)) cell_ = 1.0;
  nx_ = std::clamp(static_cast<int>(std::ceil(width / cell_)), 1, 1024);
  ny_ = std::clamp(static_cast<int>(std::ceil(height / cell_)), 1, 1024);
  auto cell_x = [&](Scalar X) {
    return std::clamp(static_cast<int>(std::floor((X - grid_x0_) / cell_)), 0, nx_ - 1);
  };
  auto cell_y = [&](Scalar Y) {
    return std::clamp(static_cast<int>(std::floor((Y - grid_y0_) / cell_)), 0, ny_ - 1);
  };
  // Counting sort into the cells each triangle's closed box overlaps. floor((X - x0) / cell) is
  // monotone in X, so a line at X in [x_lo, x_hi] falls in one of those cells.
  cell_start_.assign(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t n = 0; n < triangles_.size(); ++n) {
      const Triangle& t = triangles_[n];
      for (int cy = cell_y(t.y_lo); cy <= cell_y(t.y_hi); ++cy) {
        for (int cx = cell_x(t.x_lo); cx <= cell_x(t.x_hi); ++cx) {
          const std::size_t c = static_cast<std::size_t>(cy) * nx_ + cx;
          if (pass == 0) {
            ++cell_start_[c + 1];
          } else {
            cell_entries_[cell_start_[c]++] = {t.x_lo, t.x_hi, t.y_lo, t.y_hi, static_cast<int>(n)};
          }
        }
      }
    }
    if (pass == 0) {
      for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
      cell_entries_.assign(static_cast<std::size_t>(cell_start_.back()), CellEntry{});
    } else {
      // The second pass advanced each start to the next cell's: shift back.
      for (std::size_t c = cell_start_.size() - 1; c > 0; --c) cell_start_[c] = cell_start_[c - 1];
      cell_start_[0] = 0;
    }
  }
}

std::span<const MeshLattice::CellEntry> MeshLattice::candidates(Scalar X, Scalar Y) const {
  if (!(X >= grid_x0_ && X <= grid_x1_ && Y >= grid_y0_ && Y <= grid_y1_)) return {};
  const int cx = std::clamp(static_cast<int>(std::floor((X - grid_x0_) / cell_)), 0, nx_ - 1);
  const int cy = std::clamp(static_cast<int>(std::floor((Y - grid_y0_) / cell_)), 0, ny_ - 1);
  const std::size_t c = static_cast<std::size_t>(cy) * nx_ + cx;
  return {cell_entries_.data() + cell_start_[c],
          static_cast<std::size_t>(cell_start_[c + 1] - cell_start_[c])};
}

void MeshLattice::cut_line(Scalar X, Scalar Y) const {
  crossings_.clear();
  excluded_.clear();
  const auto& V = mesh_.vertices;
  for (const CellEntry& entry : candidates(X, Y)) {
    if (X < entry.x_lo || X > entry.x_hi || Y < entry.y_lo || Y > entry.y_hi) continue;
    const Triangle& t = triangles_[static_cast<std::size_t>(entry.triangle)];
    if (t.orientation == 0) {
      // A vertical triangle: never crossed by the perturbed line; the unperturbed one lies in
      // it along [z_lo, z_hi] of its edges' points there, when (X, Y) is on its projection.
      Scalar lo = std::numeric_limits<Scalar>::infinity(), hi = -lo;
      for (int e = 0; e < 3; ++e) {
        const Vec3 &u = V[t.v[e]], &v = V[t.v[(e + 1) % 3]];
        if (u.x() == v.x() && u.y() == v.y()) {
          if (u.x() != X || u.y() != Y) continue;
          lo = std::min({lo, u.z(), v.z()});
          hi = std::max({hi, u.z(), v.z()});
        } else if (orient2d(u, v, X, Y) == 0 && in_edge_box(u, v, X, Y)) {
          const Scalar z = z_on_edge(u, v, X, Y);
          lo = std::min(lo, z);
          hi = std::max(hi, z);
        }
      }
      if (lo <= hi) {
        excluded_.push_back(lo);
        excluded_.push_back(hi);
      }
      continue;
    }
    bool crossed = true;
    for (int e = 0; e < 3; ++e) {
      // Exact, and perturbed by the line alone: the edge's other triangle, which runs it the
      // other way, gets exactly the opposite side.
      const Vec3 &u = V[t.v[e]], &v = V[t.v[(e + 1) % 3]];
      bool on_line = false;
      const int side = perturbed_side(u, v, X, Y, on_line);
      if (on_line && in_edge_box(u, v, X, Y)) {
        const Scalar z = z_on_edge(u, v, X, Y);
        excluded_.push_back(z);
        excluded_.push_back(z);
      }
      // Strictly outside one edge is outside the closed triangle, off its other edges too.
      if (side != t.orientation) {
        crossed = false;
        if (!on_line) break;
      }
    }
    if (!crossed) continue;
    // The plane's z at (X, Y) from the vertex nearest in (x, y): exact at that vertex, and on
    // a horizontal triangle (normal (0, 0, nz) exactly).
    int r = 0;
    Scalar best = std::numeric_limits<Scalar>::infinity();
    for (int e = 0; e < 3; ++e) {
      const Vec3& w = V[t.v[e]];
      const Scalar d2 = (w.x() - X) * (w.x() - X) + (w.y() - Y) * (w.y() - Y);
      if (d2 < best) {
        best = d2;
        r = e;
      }
    }
    const Vec3& o = V[t.v[r]];
    const Scalar z =
        o.z() - (t.normal.x() * (X - o.x()) + t.normal.y() * (Y - o.y())) / t.normal.z();
    // Seen from above a counter-clockwise projection has its outward normal up: going up, the
    // line leaves the enclosed volume there.
    crossings_.push_back({z, -t.orientation});
  }
  std::sort(crossings_.begin(), crossings_.end(),
            [](const Crossing& a, const Crossing& b) { return a.z < b.z; });
}

bool MeshLattice::fluid_at(Scalar z) const {
  int winding = 0;
  for (const Crossing& c : crossings_) {
    if (!(c.z < z)) break;
    winding += c.sign;
  }
  return (winding > 0) == fluid_inside_;
}

LineSide MeshLattice::line_side(Scalar X, Scalar Y, Scalar lo, Scalar hi) const {
  cut_line(X, Y);
  for (const Crossing& c : crossings_)
    if (c.z >= lo && c.z <= hi) return LineSide::crossing;
  for (std::size_t e = 0; e < excluded_.size(); e += 2)
    if (excluded_[e + 1] >= lo && excluded_[e] <= hi) return LineSide::crossing;
  return fluid_at(lo) ? LineSide::fluid : LineSide::solid;
}

void MeshLattice::line_intervals(const Lattice& lattice, Scalar lo, Scalar hi,
                                 std::vector<std::int64_t>& out) const {
  const Scalar h = lattice.h, oz = lattice.offset.z();
  auto site = [&lattice](std::int64_t m) { return lattice.coordinate(2, m); };
  const std::size_t start = out.size();
  // The sites strictly inside (a, b) and [lo, hi]; the index estimates are corrected both ways
  // against the sites' own coordinates, as the balls' test does.
  auto open_interval = [&out, site, h, oz, lo, hi](Scalar a, Scalar b) {
    a = std::max(a, lo);
    b = std::min(b, hi);
    if (!(b > a)) return;
    auto k0 = static_cast<std::int64_t>(std::floor(a / h - oz)) + 1;
    auto k1 = static_cast<std::int64_t>(std::ceil(b / h - oz)) - 1;
    while (site(k0 - 1) > a) --k0;
    while (!(site(k0) > a)) ++k0;
    while (site(k1 + 1) < b) ++k1;
    while (!(site(k1) < b)) --k1;
    append_interval(k0, k1, out);
  };
  int winding = 0;
  Scalar previous = -std::numeric_limits<Scalar>::infinity();
  for (const Crossing& c : crossings_) {
    if ((winding > 0) == fluid_inside_) open_interval(previous, c.z);
    winding += c.sign;
    previous = c.z;
  }
  if ((winding > 0) == fluid_inside_) open_interval(previous, std::numeric_limits<Scalar>::max());
  // The wall's points on the line that no crossing marks (vertical faces, edges and vertices
  // the unperturbed line passes through): their sites [e0, e1] are taken out.
  for (std::size_t e = 0; e < excluded_.size(); e += 2) {
    // Clamped to [lo, hi], where the intervals lie: a tall face's ends stay far from overflow.
    const Scalar z_lo = std::max(excluded_[e], lo), z_hi = std::min(excluded_[e + 1], hi);
    if (z_lo > z_hi) continue;
    auto e0 = static_cast<std::int64_t>(std::ceil(z_lo / h - oz));
    auto e1 = static_cast<std::int64_t>(std::floor(z_hi / h - oz));
    while (site(e0 - 1) >= z_lo) --e0;
    while (site(e0) < z_lo) ++e0;
    while (site(e1 + 1) <= z_hi) ++e1;
    while (site(e1) > z_hi) --e1;
    if (e0 > e1) continue;
    subtract_.clear();
    for (std::size_t p = start; p < out.size(); p += 2) {
      const std::int64_t a = out[p], b = out[p + 1];
      append_interval(a, std::min(b, e0 - 1), subtract_);
      append_interval(std::max(a, e1 + 1), b, subtract_);
    }
    out.resize(start);
    out.insert(out.end(), subtract_.begin(), subtract_.end());
  }
}

void MeshLattice::visit_site_runs(const Lattice& lattice, std::span<const Ball> balls,
                                  RunSink sink) const {
  // The line's side is asked over the balls' z extent widened by two sites, and its intervals
  // over each line's extent widened the same: only the balls' own exact test trims a run.
  const Scalar margin = 2.0 * lattice.h;
  Scalar z_lo = std::numeric_limits<Scalar>::infinity(), z_hi = -z_lo;
  for (const Ball& b : balls) {
    z_lo = std::min(z_lo, b.centre.z() - b.radius);
    z_hi = std::max(z_hi, b.centre.z() + b.radius);
  }
  // runs_in_balls asks side() of a line, then intervals() of the same line: the line's cut,
  // made by side(), is kept in the scratch for intervals().
  struct Fluid {
    const MeshLattice& mesh;
    const Lattice& lattice;
    Scalar lo, hi, margin;
    LineSide side(Scalar X, Scalar Y) const { return mesh.line_side(X, Y, lo, hi); }
    void intervals(Scalar, Scalar, Scalar a, Scalar b, std::vector<std::int64_t>& out) const {
      mesh.line_intervals(lattice, a - margin, b + margin, out);
    }
  };
  runs_in_balls(lattice, balls, Fluid{*this, lattice, z_lo - margin, z_hi + margin, margin}, sink,
                runs_, wanted_, allowed_);
}

bool MeshLattice::contains(const Vec3& p) const {
  cut_line(p.x(), p.y());
  for (const Crossing& c : crossings_)
    if (c.z == p.z()) return false;
  for (std::size_t e = 0; e < excluded_.size(); e += 2)
    if (p.z() >= excluded_[e] && p.z() <= excluded_[e + 1]) return false;
  return fluid_at(p.z());
}

Scalar MeshLattice::signed_distance(const Vec3& p) const {
  const Scalar d = distance_to_mesh(mesh_, p);
  return contains(p) ? d : -d;
}

Scalar MeshLattice::max_linear_in_ball(const Vec3& x, const Vec3& k, Scalar radius) const {
  return max_linear_over_fluid(mesh_.vertices, mesh_.triangles, fluid_inside_, x, k, radius);
}

void MeshLattice::face_points(const MeshFaceRule& rule, const Vec3& x, FaceSink sink) const {
  const TriangleRule& tr = triangle_rule(rule.degree);
  const std::size_t m = tr.points.size();
  const auto& V = mesh_.vertices;
  chunk_.clear();
  auto flush_if_full = [&] {
    if (chunk_.size() < kChunk) return;
    sink(chunk_);
    chunk_.clear();
  };
  for (const Triangle& t : triangles_) {
    const Scalar bx = std::max({t.x_lo - x.x(), 0.0, x.x() - t.x_hi});
    const Scalar by = std::max({t.y_lo - x.y(), 0.0, x.y() - t.y_hi});
    const Scalar bz = std::max({t.z_lo - x.z(), 0.0, x.z() - t.z_hi});
    if (!(bx * bx + by * by + bz * bz < 1.0)) continue;
    const int n = subdivisions_for(t.longest_edge, rule.w, rule.max_subdivisions);
    const Vec3 &a = V[t.v[0]], &b = V[t.v[1]], &c = V[t.v[2]];
    const Vec3 normal = (fluid_inside_ ? 1.0 : -1.0) * t.normal / t.normal.norm();
    // The same points and weights as for_each_subdivision_point.
    const Scalar inv_n = 1.0 / n;
    const Vec3 e1 = (b - a) * inv_n, e2 = (c - a) * inv_n;
    const Scalar small_area = 0.5 * (b - a).cross(c - a).norm() * inv_n * inv_n;
    // A point of the parallelogram (i, j) is within |e1| + |e2| of P(i, j): the rows' j that
    // can reach the unit ball solve |P(i, j) - x| < reach, widened by one for round-off.
    const Scalar reach = 1.0 + e1.norm() + e2.norm();
    const Scalar A = e2.squaredNorm();
    auto add = [&](const Vec3& y, Scalar weight) {
      if (!((y - x).squaredNorm() < 1.0)) return;
      chunk_.push_back({y, normal, weight});
      flush_if_full();
    };
    for (int i = 0; i < n; ++i) {
      const Vec3 d = a + i * e1 - x;
      const Scalar B = d.dot(e2), C = d.squaredNorm() - reach * reach;
      const Scalar disc = B * B - A * C;
      if (!(disc >= 0.0)) continue;
      const Scalar root = std::sqrt(disc);
      const Scalar j_lo = std::max(0.0, std::floor((-B - root) / A) - 1.0);
      const Scalar j_hi =
          std::min(static_cast<Scalar>(n - 1 - i), std::ceil((-B + root) / A) + 1.0);
      for (int j = static_cast<int>(j_lo); j <= static_cast<int>(j_hi); ++j) {
        for (std::size_t k = 0; k < m; ++k) {
          const auto& l = tr.points[k];
          add(Vec3(a + (i + l[1]) * e1 + (j + l[2]) * e2), tr.weights[k] * small_area);
        }
        if (i + j + 1 >= n) continue;
        for (std::size_t k = 0; k < m; ++k) {
          const auto& l = tr.points[k];
          add(Vec3(a + (i + 1 - l[1]) * e1 + (j + 1 - l[0]) * e2), tr.weights[k] * small_area);
        }
      }
    }
  }
  if (!chunk_.empty()) sink(chunk_);
  chunk_.clear();
}

namespace {

// Sub-triangles of a triangle that can reach a unit ball (see face_points_bound), `disc2` the
// squared radius of the disc of the triangle's plane they lie in.
std::size_t reaching_subtriangles(int n, Scalar area, Scalar disc2) {
  const auto all = static_cast<Scalar>(n) * n;
  const Scalar in_disc = std::ceil(kPi * disc2 * all / area) + 1.0;
  return static_cast<std::size_t>(std::min(all, in_disc));
}

}  // namespace

std::size_t MeshLattice::face_points_bound(const MeshFaceRule& rule, const Vec3& x) const {
  const std::size_t m = triangle_rule(rule.degree).points.size();
  std::size_t count = 0;
  for (const Triangle& t : triangles_) {
    const Scalar bx = std::max({t.x_lo - x.x(), 0.0, x.x() - t.x_hi});
    const Scalar by = std::max({t.y_lo - x.y(), 0.0, x.y() - t.y_hi});
    const Scalar bz = std::max({t.z_lo - x.z(), 0.0, x.z() - t.z_hi});
    if (!(bx * bx + by * by + bz * bz < 1.0)) continue;
    const int n = subdivisions_for(t.longest_edge, rule.w, rule.max_subdivisions);
    // The ball of radius 1 + w cuts the triangle's plane, at distance delta, in a disc of
    // squared radius (1 + w)^2 - delta^2 (delta's round-off is far below w's margin).
    const Scalar reach = 1.0 + rule.w;
    const Scalar delta = std::abs(t.normal.dot(x - mesh_.vertices[t.v[0]])) / (2.0 * t.area);
    const Scalar disc2 = std::max(0.0, (reach - delta) * (reach + delta));
    count += reaching_subtriangles(n, t.area, disc2) * m;
  }
  return count;
}

std::size_t MeshLattice::face_points_bound(const MeshFaceRule& rule) const {
  const std::size_t m = triangle_rule(rule.degree).points.size();
  std::size_t count = 0;
  for (const Triangle& t : triangles_) {
    const int n = subdivisions_for(t.longest_edge, rule.w, rule.max_subdivisions);
    count += reaching_subtriangles(n, t.area, (1.0 + rule.w) * (1.0 + rule.w)) * m;
  }
  return count;
}

}  // namespace sphbim::detail
