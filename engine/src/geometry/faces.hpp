#pragma once
// Faces along a straight piece of a 2D wall, the one tiling every 2D geometry uses: faces of
// length w with centres c_j = base + (j + phase) w along the piece's tangent, j in [j_min, j_max],
// each carrying the Gauss-Legendre points of the face layout; only the points strictly inside
// the unit support of the probe are summed. visit_line_faces walks the faces and their points;
// the boundary sum (add_line_face_points) and the drawn scene (discretization.cpp) both use it.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "geometry/wall_geometry.hpp"

namespace sphbim::detail {

struct LineFaces {
  Vec2 origin = Vec2::Zero();
  Vec2 tangent = Vec2::UnitY();
  Vec2 normal_out = -Vec2::UnitX();
  Scalar base = 0, phase = 0;  ///< centres at base + (j + phase) w
  Scalar w = 1;
  std::int64_t j_min = INT64_MIN / 4, j_max = INT64_MAX / 4;
};

/// A line of faces reaching into the unit support of a probe, with its chord s in [s_lo, s_hi]
/// there: what a 2D geometry's face_points tiles (WallGeometry::face_lines).
struct FaceLine {
  LineFaces faces;
  Scalar s_lo = 0, s_hi = 0;
};

/// Walks the faces of `faces` reaching into [s_lo, s_hi] (the chord of the unit disc about x):
/// `on_face(s_start, s_end)` for each face, then `on_point(point, inside)` for each of its
/// Gauss-Legendre points, `inside` when it lies strictly inside the unit disc about x.
template <class OnFace, class OnPoint>
void visit_line_faces(const LineFaces& faces, const FaceLayout& layout, const Vec2& x, Scalar s_lo,
                      Scalar s_hi, OnFace&& on_face, OnPoint&& on_point) {
  const Scalar w = faces.w, half = 0.5 * w;
  // The probe seen from the line: its distance d and its foot along the tangent.
  const Vec2 v = x - faces.origin;
  const Scalar d = v.dot(-faces.normal_out), foot = v.dot(faces.tangent);
  // Faces reaching into [s_lo, s_hi]: |c_j - s| < w / 2 for some s in it.
  const auto j0 =
      std::max(faces.j_min,
               static_cast<std::int64_t>(std::floor((s_lo - faces.base - half) / w - faces.phase)));
  const auto j1 =
      std::min(faces.j_max,
               static_cast<std::int64_t>(std::ceil((s_hi - faces.base + half) / w - faces.phase)));
  const Vec3 normal(faces.normal_out.x(), faces.normal_out.y(), 0.0);
  for (std::int64_t j = j0; j <= j1; ++j) {
    const Scalar centre = faces.base + (static_cast<Scalar>(j) + faces.phase) * w;
    on_face(centre - half, centre + half);
    for (std::size_t q = 0; q < layout.nodes.size(); ++q) {
      const Scalar s = centre + half * layout.nodes[q], t = s - foot;
      const Vec2 p = faces.origin + s * faces.tangent;
      on_point(FacePoint{Vec3(p.x(), p.y(), 0.0), normal, half * layout.weights[q]},
               std::sqrt(d * d + t * t) < 1.0);
    }
  }
}

/// Appends the face points of `faces` strictly inside the unit disc about x whose parameter s
/// (along the tangent from the origin) lies in [s_lo, s_hi], the piece's chord in the support.
void add_line_face_points(const LineFaces& faces, const FaceLayout& layout, const Vec2& x,
                          Scalar s_lo, Scalar s_hi, std::vector<FacePoint>& out);

}  // namespace sphbim::detail
