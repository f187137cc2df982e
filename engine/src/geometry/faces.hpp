#pragma once
// Faces along a straight piece of a 2D wall, the one tiling every 2D geometry uses: faces of
// length w with centres c_j = base + (j + phase) w along the piece's tangent, j in [j_min, j_max],
// each carrying the Gauss-Legendre points of the face layout; only the points strictly inside
// the unit support of the probe are kept.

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

/// Appends the face points of `faces` strictly inside the unit disc about x whose parameter s
/// (along the tangent from the origin) lies in [s_lo, s_hi], the piece's chord in the support.
void add_line_face_points(const LineFaces& faces, const FaceLayout& layout, const Vec2& x,
                          Scalar s_lo, Scalar s_hi, std::vector<FacePoint>& out);

}  // namespace sphbim::detail
