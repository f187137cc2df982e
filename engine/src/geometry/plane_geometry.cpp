#include "geometry/plane_geometry.hpp"

#include <algorithm>
#include <cmath>

#include "geometry/faces.hpp"
#include "numerics/references.hpp"
#include "sphbim/wall.hpp"

namespace sphbim::detail {

void PlaneGeometry::visit_site_runs(const Lattice& lattice, std::span<const Ball> balls,
                                    RunSink sink) const {
  if (balls.size() == 1) {
    support_runs(lattice, balls[0], sink);
    return;
  }
  // A line of the lattice at x = X is wholly in the fluid when X > 0, wholly outside otherwise.
  struct Fluid {
    static LineSide side(Scalar X, Scalar) { return X > 0.0 ? LineSide::fluid : LineSide::solid; }
    static void intervals(Scalar, Scalar, Scalar, Scalar, std::vector<std::int64_t>&) {}
  };
  runs_in_balls(lattice, balls, Fluid{}, sink, runs_, wanted_, allowed_);
}

void PlaneGeometry::support_runs(const Lattice& lattice, const Ball& ball, RunSink sink) const {
  // One ball: every line of the fluid side is one run, the ball's chord of it. The columns
  // start at the first one strictly in the fluid (X > 0).
  constexpr std::size_t kChunk = 512;
  runs_.clear();
  std::int64_t i_first = 0, i_last = -1;
  lattice.index_range(0, ball.centre.x(), ball.radius, i_first, i_last);
  while (i_first <= i_last && !(lattice.coordinate(0, i_first) > 0.0)) ++i_first;
  for (std::int64_t i = i_first; i <= i_last; ++i) {
    const Scalar u = lattice.coordinate(0, i) - ball.centre.x();
    const Scalar disk2 = (ball.radius - u) * (ball.radius + u);  // exact near the sphere
    if (!(disk2 > 0.0)) continue;
    if (dimension_ == 2) {
      std::int64_t first = 0, last = -1;
      if (indices_in_ball(lattice, ball, u * u, std::sqrt(disk2), first, last))
        runs_.push_back({i, 0, first, last - first + 1});
      continue;
    }
    std::int64_t k_first = 0, k_last = -1;
    lattice.index_range(1, ball.centre.y(), std::sqrt(disk2), k_first, k_last);
    for (std::int64_t k = k_first; k <= k_last; ++k) {
      const Scalar v = lattice.coordinate(1, k) - ball.centre.y(), half2 = disk2 - v * v;
      if (!(half2 > 0.0)) continue;
      std::int64_t first = 0, last = -1;
      if (indices_in_ball(lattice, ball, u * u + v * v, std::sqrt(half2), first, last))
        runs_.push_back({i, k, first, last - first + 1});
    }
    if (runs_.size() >= kChunk) {
      sink(runs_);
      runs_.clear();
    }
  }
  if (!runs_.empty()) sink(runs_);
}

void PlaneGeometry::face_points(const FaceLayout& faces, const Vec3& x, FaceSink sink) const {
  const Scalar d = x.x();
  if (!(d < 1.0)) return;
  const Scalar L2 = (1.0 - d) * (1.0 + d), L = std::sqrt(L2);  // the wall's chord, exact near d = 1
  if (dimension_ == 2) {
    chunk_.clear();
    face_lines(faces, x, lines_);
    for (const FaceLine& line : lines_)
      add_line_face_points(line.faces, faces, Vec2(x.x(), x.y()), line.s_lo, line.s_hi, chunk_);
    sink(chunk_);
    return;
  }
  // 3D: square faces, k x k Gauss points each (weights (w/2)^2 w_a w_b), one chunk per line of
  // points at fixed y; only those in the disc of radius L where the wall cuts the support.
  const Scalar half = 0.5 * faces.w;
  const Vec3 normal = -Vec3::UnitX();
  auto face_range = [&](Scalar c, Scalar half_width, std::int64_t& first, std::int64_t& last) {
    first = static_cast<std::int64_t>(std::floor((c - half_width - half) / faces.w - faces.offset));
    last = static_cast<std::int64_t>(std::ceil((c + half_width + half) / faces.w - faces.offset));
  };
  std::int64_t k_first = 0, k_last = -1;
  face_range(x.y(), L, k_first, k_last);
  for (std::int64_t k = k_first; k <= k_last; ++k) {
    const Scalar centre_y = (static_cast<Scalar>(k) + faces.offset) * faces.w;
    for (std::size_t a = 0; a < faces.nodes.size(); ++a) {
      const Scalar y = centre_y + half * faces.nodes[a], ty = y - x.y();
      const Scalar rest2 = L2 - ty * ty;
      if (!(rest2 > 0.0)) continue;
      std::int64_t m_first = 0, m_last = -1;
      face_range(x.z(), std::sqrt(rest2), m_first, m_last);
      chunk_.clear();
      for (std::int64_t m = m_first; m <= m_last; ++m) {
        const Scalar centre_z = (static_cast<Scalar>(m) + faces.offset) * faces.w;
        for (std::size_t b = 0; b < faces.nodes.size(); ++b) {
          const Scalar z = centre_z + half * faces.nodes[b], tz = z - x.z();
          if (!(d * d + ty * ty + tz * tz < 1.0)) continue;
          chunk_.push_back(
              {Vec3(0.0, y, z), normal, half * half * faces.weights[a] * faces.weights[b]});
        }
      }
      sink(chunk_);
    }
  }
}

void PlaneGeometry::face_lines(const FaceLayout& faces, const Vec3& x,
                               std::vector<FaceLine>& out) const {
  out.clear();
  const Scalar d = x.x();
  if (dimension_ != 2 || !(d < 1.0)) return;
  // One line, centres at (0, (k + offset) w); the wall's chord in the support, exact near d = 1.
  const Scalar L = std::sqrt((1.0 - d) * (1.0 + d));
  const LineFaces line{Vec2::Zero(), Vec2::UnitY(), -Vec2::UnitX(), 0.0, faces.offset, faces.w};
  out.push_back({line, x.y() - L, x.y() + L});
}

Scalar PlaneGeometry::face_points_bound(Scalar w, int points_per_face, const Vec3&) const {
  // A chord of 2 R in 2D, a disc of radius R in 3D.
  const Scalar per_side = (2.0 / w + 2.0) * points_per_face;
  return dimension_ == 3 ? per_side * per_side : per_side;
}

WallFactorAt PlaneGeometry::wall_factor(const Kernel& unit_kernel, const Vec3& x) const {
  const WallFactor f = plane_wall_factor(unit_kernel, std::clamp(x.x(), 0.0, 1.0));
  return {f.gamma, f.one_minus_gamma, Vec3(f.grad_gamma_normal, 0.0, 0.0)};
}

void PlaneGeometry::references(const Kernel& unit_kernel, std::span<const Field> unit_fields,
                               Operator op, const Vec3& x, ReferenceRequest request, Scalar gamma,
                               std::span<ReferenceSet> out) const {
  Section s;
  section(x, s);
  if (dimension_ == 2 || (x.y() == 0.0 && x.z() == 0.0)) {
    references_on_section(s, unit_kernel, unit_fields, op, x, request, gamma, out);
    return;
  }
  // 3D off the axis: the meridian integrals are about the normal through the origin, so the
  // fields are moved to put the probe's foot there (the plane is the same plane).
  const Vec3 foot(0.0, x.y(), x.z());
  std::vector<Field> moved;
  for (const Field& f : unit_fields) moved.push_back(field_translated(f, foot));
  references_on_section(s, unit_kernel, moved, op, Vec3(x.x(), 0.0, 0.0), request, gamma, out);
}

void PlaneGeometry::section(const Vec3& x, Section& out) const {
  // 2D: the wall line through the foot (0, y) of the probe. 3D: the meridian half plane of the
  // normal through the probe, (X, s) with s the distance from that normal, whose wall is X = 0.
  out.x = dimension_ == 2 ? Vec2(x.x(), x.y()) : Vec2(x.x(), 0.0);
  out.pieces.clear();
  out.on_wall = !(x.x() > 0.0);
  out.axial = dimension_ == 3;
  out.geometry = this;
  const Scalar d = std::max(x.x(), 0.0);
  if (!(d < 1.0)) return;
  const Scalar L = std::sqrt((1.0 - d) * (1.0 + d));
  out.pieces.push_back({Vec2(0.0, out.x.y()), Vec2::UnitY(), Vec2::UnitX(), -L, L});
}

Scalar PlaneGeometry::max_linear_in_ball(const Vec3& x, const Vec3& k, Scalar radius) const {
  // The fluid part of the ball about x is bounded by the ball and the wall's disc (2D: chord):
  // k . y is largest at x + radius k / |k| when that is in the fluid, else on the disc's rim.
  const Vec3 kd = dimension_ == 3 ? k : Vec3(k.x(), k.y(), 0.0);
  const Scalar norm = kd.norm();
  if (norm == 0.0) return 0.0;
  const Vec3 top = x + radius * kd / norm;
  if (top.x() > 0.0 || x.x() >= radius) return kd.dot(top);
  const Scalar d = std::max(x.x(), 0.0), L = std::sqrt((radius - d) * (radius + d));
  return kd.y() * x.y() + kd.z() * x.z() + L * std::hypot(kd.y(), kd.z());
}

}  // namespace sphbim::detail
