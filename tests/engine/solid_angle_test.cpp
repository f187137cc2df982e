// The solid angle of a triangle against exact values: an octant's face, a closed tetrahedron's
// 4 pi inside and 0 outside (up to a vertex), the octant on its vertex, and the sign of an
// inward-facing triangle.
#include "geometry/solid_angle.hpp"

#include <gtest/gtest.h>

#include <array>

namespace sphbim::test {
namespace {

using detail::triangle_solid_angle;

TEST(SolidAngle, TheOctantsFaceIsAnEighthOfTheSphere) {
  // Counter-clockwise seen from (1, 1, 1): its right-hand normal points away from the origin.
  const Scalar omega =
      triangle_solid_angle(Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ(), Vec3::Zero());
  EXPECT_NEAR(omega, 4.0 * kPi / 8.0, 1e-15);
  EXPECT_NEAR(triangle_solid_angle(Vec3::UnitX(), Vec3::UnitZ(), Vec3::UnitY(), Vec3::Zero()),
              -4.0 * kPi / 8.0, 1e-15);
}

TEST(SolidAngle, AClosedTetrahedronCoversTheSphereFromInsideAndNothingFromOutside) {
  const std::array<Vec3, 4> v = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  // Outward, counter-clockwise seen from outside.
  const std::array<std::array<int, 3>, 4> t = {{{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}};
  auto total = [&](const Vec3& x) {
    Scalar s = 0;
    for (const auto& f : t) s += triangle_solid_angle(v[f[0]], v[f[1]], v[f[2]], x);
    return s;
  };
  EXPECT_NEAR(total(Vec3(0.1, 0.2, 0.3)), 4.0 * kPi, 1e-14);
  EXPECT_NEAR(total(Vec3(0.25, 0.25, 0.25)), 4.0 * kPi, 1e-14);
  EXPECT_NEAR(total(Vec3(1.0, 1.0, 1.0)), 0.0, 1e-14);
  EXPECT_NEAR(total(Vec3(-3.0, 0.2, 0.1)), 0.0, 1e-14);
  // Just inside a vertex it is still the whole sphere; on the vertex itself the three faces
  // through it subtend nothing and the opposite one the octant, the fluid's share there.
  EXPECT_NEAR(total(Vec3(1e-14, 1e-14, 1e-14)), 4.0 * kPi, 1e-12);
  EXPECT_NEAR(total(Vec3::Zero()), 4.0 * kPi / 8.0, 1e-15);
}

}  // namespace
}  // namespace sphbim::test
