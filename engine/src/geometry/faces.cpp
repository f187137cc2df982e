#include "geometry/faces.hpp"

#include <algorithm>
#include <cmath>

namespace sphbim::detail {

void add_line_face_points(const LineFaces& faces, const FaceLayout& layout, const Vec2& x,
                          Scalar s_lo, Scalar s_hi, std::vector<FacePoint>& out) {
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
    for (std::size_t q = 0; q < layout.nodes.size(); ++q) {
      const Scalar s = centre + half * layout.nodes[q], t = s - foot;
      if (!(std::sqrt(d * d + t * t) < 1.0)) continue;
      const Vec2 p = faces.origin + s * faces.tangent;
      out.push_back({Vec3(p.x(), p.y(), 0.0), normal, half * layout.weights[q]});
    }
  }
}

}  // namespace sphbim::detail
