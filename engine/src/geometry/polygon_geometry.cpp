#include "geometry/polygon_geometry.hpp"

#include <algorithm>
#include <cmath>

#include "numerics/references.hpp"
#include "sphbim/wall.hpp"

namespace sphbim::detail {

PolygonGeometry PolygonGeometry::plane() {
  PolygonGeometry g(PolygonWall::open({Vec2(0.0, 1.0), Vec2(0.0, -1.0)}, "wall"));
  g.plane_faces_ = true;
  return g;
}

void PolygonGeometry::pieces_near(const Vec2& x, Scalar radius, std::vector<NearPiece>& out) const {
  out.clear();
  for (const WallPiece& p : wall_.pieces()) {
    const Vec2 r = x - p.origin;
    const Scalar delta = std::abs(r.dot(p.normal));
    if (!(delta < radius)) continue;
    const Scalar foot = r.dot(p.tangent), half = std::sqrt((radius - delta) * (radius + delta));
    const Scalar lo = std::max(p.lo, foot - half), hi = std::min(p.hi, foot + half);
    if (hi > lo) out.push_back({&p, lo, hi});
  }
}

void PolygonGeometry::column_intervals(const Lattice& lattice, Scalar X, Scalar lo, Scalar hi,
                                       const std::vector<NearPiece>& crossing,
                                       std::vector<std::int64_t>& intervals) const {
  const Scalar h = lattice.h, oy = lattice.offset.y();
  // The column's crossings with the wall split it into intervals wholly in or out of the
  // fluid; a piece along the column (x = X) makes every site's side its own question.
  cuts_.assign({lo, hi});
  bool along_wall = false;
  for (const NearPiece& p : crossing) {
    const WallPiece& w = *p.piece;
    if (std::abs(w.tangent.x()) < 1e-14) {
      along_wall = along_wall || std::abs(X - w.origin.x()) <= 1e-12;
      continue;
    }
    const Scalar s = (X - w.origin.x()) / w.tangent.x();
    if (s >= p.s_lo && s <= p.s_hi) cuts_.push_back(w.origin.y() + s * w.tangent.y());
  }
  std::sort(cuts_.begin() + 2, cuts_.end());
  cuts_.push_back(cuts_[1]);
  Scalar lower = cuts_[0];
  for (std::size_t c = 2; c < cuts_.size(); ++c) {
    const Scalar upper = std::clamp(cuts_[c], lower, cuts_[1]);
    if (upper > lower && (along_wall || wall_.contains(Vec2(X, 0.5 * (lower + upper))))) {
      auto k0 = static_cast<std::int64_t>(std::floor(lower / h - oy)) + 1;
      auto k1 = static_cast<std::int64_t>(std::ceil(upper / h - oy)) - 1;
      // Strictly inside (lower, upper): the index bounds may be off by one in round-off.
      while (k0 <= k1 && !(lattice.coordinate(1, k0) > lower)) ++k0;
      while (k0 <= k1 && !(lattice.coordinate(1, k1) < upper)) --k1;
      if (!along_wall) {
        if (k0 <= k1) {
          intervals.push_back(k0);
          intervals.push_back(k1);
        }
      } else {
        for (std::int64_t k = k0; k <= k1; ++k) {
          if (!wall_.contains(Vec2(X, lattice.coordinate(1, k)))) continue;
          if (!intervals.empty() && intervals.back() == k - 1) {
            intervals.back() = k;
          } else {
            intervals.push_back(k);
            intervals.push_back(k);
          }
        }
      }
    }
    lower = upper;
  }
}

void PolygonGeometry::visit_site_runs(const Lattice& lattice, std::span<const Ball> balls,
                                      RunSink sink) const {
  // The column's fluid intervals are taken over the balls' extent widened by two sites, so
  // that only the balls' own exact test trims the ends of a run. The pieces that may cross a
  // column there: those near the one ball, or every piece for several (a gap between balls
  // must not hide a crossing).
  const Scalar margin = 2.0 * lattice.h;
  std::vector<NearPiece>& crossing = near_;
  if (balls.size() == 1) {
    pieces_near(Vec2(balls[0].centre.x(), balls[0].centre.y()), balls[0].radius + 2.0 * margin,
                crossing);
  } else {
    crossing.clear();
    for (const WallPiece& p : wall_.pieces()) crossing.push_back({&p, p.lo, p.hi});
  }
  struct Fluid {
    const PolygonGeometry& geometry;
    const Lattice& lattice;
    const std::vector<NearPiece>& crossing;
    Scalar margin;
    static LineSide side(Scalar, Scalar) { return LineSide::crossing; }
    void intervals(Scalar X, Scalar, Scalar lo, Scalar hi, std::vector<std::int64_t>& out) const {
      geometry.column_intervals(lattice, X, lo - margin, hi + margin, crossing, out);
    }
  };
  runs_in_balls(lattice, balls, Fluid{*this, lattice, crossing, margin}, sink, runs_, wanted_,
                allowed_);
}

void PolygonGeometry::face_points(const FaceLayout& faces, const Vec3& x3, FaceSink sink) const {
  const Vec2 x(x3.x(), x3.y());
  chunk_.clear();
  face_lines(faces, x3, lines_);
  for (const FaceLine& line : lines_)
    add_line_face_points(line.faces, faces, x, line.s_lo, line.s_hi, chunk_);
  sink(chunk_);
}

void PolygonGeometry::face_lines(const FaceLayout& faces, const Vec3& x3,
                                 std::vector<FaceLine>& out) const {
  const Vec2 x(x3.x(), x3.y());
  out.clear();
  if (plane_faces_) {
    // The plane's faces: one line, centres at (0, (k + offset) w).
    const Scalar d = x.x();
    if (d < 1.0) {
      const Scalar L = std::sqrt((1.0 - d) * (1.0 + d));
      const LineFaces line{Vec2::Zero(), Vec2::UnitY(), -Vec2::UnitX(), 0.0, faces.offset, faces.w};
      out.push_back({line, x.y() - L, x.y() + L});
    }
    return;
  }
  pieces_near(x, 1.0, near_);
  for (const NearPiece& p : near_) {
    const WallPiece& w = *p.piece;
    LineFaces line{w.origin, w.tangent, -w.normal, 0.0, 0.5, faces.w};
    if (!w.is_ray()) {
      // A segment: ceil(L / w) equal faces meeting at its vertices.
      const Scalar length = w.hi - w.lo;
      const auto n =
          std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(length / faces.w - 1e-9)));
      line.w = length / static_cast<Scalar>(n);
      line.base = w.lo;
      line.j_min = 0;
      line.j_max = n - 1;
    } else if (w.first_vertex < 0) {
      line.j_max = -1;  // (-inf, 0]: faces of w counted down from the vertex
    } else {
      line.j_min = 0;  // [0, inf): faces of w from the vertex
    }
    out.push_back({line, p.s_lo, p.s_hi});
  }
}

Scalar PolygonGeometry::face_points_bound(Scalar w, int points_per_face, const Vec3&) const {
  if (plane_faces_) return (2.0 / w + 2.0) * points_per_face;
  Scalar points = 0;
  for (const WallPiece& piece : wall_.pieces()) {
    const Scalar chord = std::min(2.0, piece.hi - piece.lo);
    points += (chord / w + 2.0) * points_per_face;
  }
  return points;
}

WallFactorAt PolygonGeometry::wall_factor(const Kernel& unit_kernel, const Vec3& x3) const {
  const Vec2 x(x3.x(), x3.y());
  if (plane_faces_) {
    // The plane's closed form, as the plane geometry has it.
    const WallFactor f = plane_wall_factor(unit_kernel, std::clamp(x.x(), 0.0, 1.0));
    return {f.gamma, f.one_minus_gamma, Vec3(f.grad_gamma_normal, 0.0, 0.0)};
  }
  if (const auto* c2 = std::get_if<WendlandC2>(&unit_kernel)) {
    const PolygonWallFactor f = polygon_wall_factor(wall_, *c2, x);
    return {f.gamma, f.one_minus_gamma, Vec3(f.grad_gamma.x(), f.grad_gamma.y(), 0.0)};
  }
  Section s;
  section(x3, s);
  return wall_factor_by_quadrature(unit_kernel, s);
}

void PolygonGeometry::references(const Kernel& unit_kernel, std::span<const Field> unit_fields,
                                 Operator op, const Vec3& x, ReferenceRequest request, Scalar gamma,
                                 std::span<ReferenceSet> out) const {
  Section s;
  section(x, s);
  references_on_section(s, unit_kernel, unit_fields, op, x, request, gamma, out);
}

void PolygonGeometry::section(const Vec3& x3, Section& out) const {
  const Vec2 x(x3.x(), x3.y());
  out.x = x;
  out.axial = false;
  out.geometry = this;
  out.on_wall = wall_.signed_distance(x) <= 1e-12;
  pieces_near(x, 1.0, near_);
  out.pieces.clear();
  for (const NearPiece& p : near_)
    out.pieces.push_back({p.piece->origin, p.piece->tangent, p.piece->normal, p.s_lo, p.s_hi});
}

Scalar PolygonGeometry::max_linear_in_ball(const Vec3& x3, const Vec3& k3, Scalar radius) const {
  // The fluid part of the ball is bounded by pieces and arcs: k . y is largest at a chord end,
  // or inside an arc at x + radius k / |k|.
  const Vec2 x(x3.x(), x3.y()), k(k3.x(), k3.y());
  pieces_near(x, radius, near_);
  const Scalar norm = k.norm();
  Scalar best = k.dot(x) - norm * radius;
  const Vec2 top = norm > 0.0 ? Vec2(x + radius * k / norm) : x;
  if (near_.empty() || wall_.contains(top)) best = k.dot(top);
  for (const NearPiece& p : near_)
    for (const Scalar s : {p.s_lo, p.s_hi})
      best = std::max(best, k.dot(p.piece->origin + s * p.piece->tangent));
  return best;
}

}  // namespace sphbim::detail

namespace sphbim {

PolygonWallFactor polygon_wall_factor_by_quadrature(const PolygonWall& wall, const Kernel& kernel,
                                                    const Vec2& x) {
  // In units of R, where the geometry and the integrator work.
  const Scalar R = std::visit([](const auto& k) { return k.support_radius(); }, kernel);
  std::vector<Vec2> vertices;
  for (const Vec2& v : wall.vertices()) vertices.push_back(v / R);
  const FluidSide side = wall.signed_area() > 0.0 ? FluidSide::inside : FluidSide::outside;
  const detail::PolygonGeometry geometry(wall.is_closed() ? PolygonWall::closed(vertices, side)
                                                          : PolygonWall::open(vertices));
  const int dimension = std::visit([](const auto& k) { return k.dimension(); }, kernel);
  const Kernel unit = std::visit(
      [&](const auto& k) { return make_kernel(std::decay_t<decltype(k)>::type, 1.0, dimension); },
      kernel);
  detail::Section section;
  geometry.section(Vec3(x.x() / R, x.y() / R, 0.0), section);
  const detail::WallFactorAt f = detail::wall_factor_by_quadrature(unit, section);
  return {f.gamma, f.one_minus_gamma, Vec2(f.grad_gamma.x(), f.grad_gamma.y()) / R};
}

}  // namespace sphbim
