#include "geometry/faces.hpp"

namespace sphbim::detail {

void add_line_face_points(const LineFaces& faces, const FaceLayout& layout, const Vec2& x,
                          Scalar s_lo, Scalar s_hi, std::vector<FacePoint>& out) {
  visit_line_faces(
      faces, layout, x, s_lo, s_hi, [](Scalar, Scalar) {},
      [&](const FacePoint& p, bool inside) {
        if (inside) out.push_back(p);
      });
}

}  // namespace sphbim::detail
