// The disorder generator (engine/src/numerics/disorder.hpp, internal): counter-based normals
// drawn by a ziggurat. Its moments and tails are checked against N(0, 1) with their sampling
// errors, so a wrong layer table or a biased tail would fail.

#include <gtest/gtest.h>

#include <cmath>

#include "numerics/disorder.hpp"

namespace sphbim::test {
namespace {

struct Moments {
  double n = 0, mean = 0, var = 0, skew = 0, kurt = 0, beyond3 = 0, beyond4 = 0;
};

Moments draw_moments(std::uint64_t seed, int sites) {
  double s1 = 0, s2 = 0, s3 = 0, s4 = 0, t3 = 0, t4 = 0, n = 0;
  for (int i = 0; i < sites; ++i) {
    for (int k = 0; k < sites; ++k) {
      detail::SiteRandom random(seed, 0, i, k);
      for (int q = 0; q < 2; ++q) {
        const double x = random.normal();
        s1 += x;
        s2 += x * x;
        s3 += x * x * x;
        s4 += x * x * x * x;
        t3 += std::abs(x) > 3.0 ? 1 : 0;
        t4 += std::abs(x) > 4.0 ? 1 : 0;
        ++n;
      }
    }
  }
  return {n, s1 / n, s2 / n, s3 / n, s4 / n, t3 / n, t4 / n};
}

TEST(SiteRandom, NormalsHaveTheMomentsAndTailsOfNZeroOne) {
  const Moments m = draw_moments(2024, 2000);  // 8e6 deviates
  const double n = m.n;
  // Five standard errors of each estimator under N(0, 1).
  EXPECT_NEAR(m.mean, 0.0, 5.0 * std::sqrt(1.0 / n));
  EXPECT_NEAR(m.var, 1.0, 5.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(m.skew, 0.0, 5.0 * std::sqrt(15.0 / n));
  EXPECT_NEAR(m.kurt, 3.0, 5.0 * std::sqrt(96.0 / n));
  const double p3 = std::erfc(3.0 / std::sqrt(2.0)), p4 = std::erfc(4.0 / std::sqrt(2.0));
  EXPECT_NEAR(m.beyond3, p3, 5.0 * std::sqrt(p3 / n));  // the ziggurat's tail and wedges
  EXPECT_NEAR(m.beyond4, p4, 5.0 * std::sqrt(p4 / n));
}

TEST(SiteRandom, SameSiteSameBitsOtherSiteOtherBits) {
  detail::SiteRandom a(7, 3, 11, -5), b(7, 3, 11, -5), c(7, 3, 11, -4), d(7, 4, 11, -5);
  const double x = a.normal();
  EXPECT_EQ(x, b.normal());
  EXPECT_NE(x, c.normal());
  EXPECT_NE(x, d.normal());
}

}  // namespace
}  // namespace sphbim::test
