// The disorder generator (engine/src/numerics/disorder.hpp, internal): Philox4x32-10 against
// Random123's known answers, Box-Muller's polynomials against libm, the documented blocks of a
// site, the normals' moments, their
// distribution (Kolmogorov-Smirnov) and their independence across seeds, realizations,
// neighbouring sites and the two normals of a pair, and the SIMD draw of displace_cloud against
// the scalar SiteRandom, bit for bit.

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "geometry/plane_geometry.hpp"
#include "numerics/disorder.hpp"

namespace sphbim::test {
namespace {

struct KnownAnswer {
  std::uint32_t counter[4], key[2], expected[4];
};

TEST(Philox4x32, MatchesRandom123KnownAnswers) {
  // Random123 1.14, tests/kat_vectors, the three "philox4x32 10" lines (counter, key, output):
  // zeros, ones, and the hexadecimal digits of pi. Each checks the multipliers, the Weyl
  // constants, the order of rounds and key bumps, and the count of rounds.
  const KnownAnswer answers[] = {
      {{0, 0, 0, 0}, {0, 0}, {0x6627e8d5, 0xe169c58d, 0xbc57ac4c, 0x9b00dbd8}},
      {{0xffffffff, 0xffffffff, 0xffffffff, 0xffffffff},
       {0xffffffff, 0xffffffff},
       {0x408f276d, 0x41c83b0e, 0xa20bc7c6, 0x6d5451fd}},
      {{0x243f6a88, 0x85a308d3, 0x13198a2e, 0x03707344},
       {0xa4093822, 0x299f31d0},
       {0xd16cfe09, 0x94fdcceb, 0x5001e420, 0x24126ea1}},
  };
  for (const KnownAnswer& a : answers) {
    const detail::Philox4x32 out = detail::philox4x32_10(a.counter[0], a.counter[1], a.counter[2],
                                                         a.counter[3], a.key[0], a.key[1]);
    for (int w = 0; w < 4; ++w) EXPECT_EQ(out.v[w], a.expected[w]) << "word " << w;
  }
}

TEST(Philox4x32, SixteenLanesAreSixteenBlocks) {
  // The draw's SIMD form (AVX-512 intrinsics where the build has them) against the scalar
  // function, the counter stepping along word 1 and along word 2, across the 2^32 wrap.
  const std::uint32_t bases[][4] = {{0, 0, 0, 0},
                                    {0x243f6a88, 0xfffffff8, 0x13198a2e, 0x03707344},
                                    {7, 0x80000000, 0xfffffff9, 1}};
  for (const auto& c : bases) {
    for (const int along : {1, 2}) {
      const std::uint64_t key = detail::disorder_key(c[0], c[1]);
      std::uint32_t out[4][detail::kPhiloxLanes];
      detail::philox4x32_10_lanes(c[0], c[1], c[2], c[3], along, key, out);
      for (int n = 0; n < detail::kPhiloxLanes; ++n) {
        const auto step = static_cast<std::uint32_t>(n);
        const detail::Philox4x32 block = detail::philox4x32_10(
            c[0], c[1] + (along == 1 ? step : 0u), c[2] + (along == 2 ? step : 0u), c[3],
            static_cast<std::uint32_t>(key), static_cast<std::uint32_t>(key >> 32));
        for (int w = 0; w < 4; ++w)
          EXPECT_EQ(out[w][n], block.v[w]) << "lane " << n << " word " << w;
      }
    }
  }
}

TEST(BoxMuller, LogAndSinCosPolynomialsAgreeWithLibm) {
  // Every exponent of u in [2^-32, 1], mantissas across [1, 2) and at the sqrt 2 switch, against
  // libm's double log of the same float.
  double worst_log = 0;
  for (int e = 0; e <= 32; ++e) {
    for (int n = 0; n <= 1000; ++n) {
      const float u = std::ldexp(
          1.0f + static_cast<float>(n) / 1000.0f - (n == 1000 ? 0x1.0p-23f : 0.0f), -e - 1);
      if (u < 0x1.0p-32f) continue;
      const double exact = std::log(static_cast<double>(u));
      const double err = std::abs(static_cast<double>(detail::disorder_log(u)) - exact);
      worst_log = std::max(worst_log, err / std::max(1.0, std::abs(exact)));
    }
  }
  EXPECT_EQ(detail::disorder_log(1.0f), 0.0f);
  EXPECT_LE(worst_log, 2e-7);
  double worst_sin = 0, worst_cos = 0;
  for (int n = 0; n <= 100000; ++n) {
    const float a = static_cast<float>(std::numbers::pi / 4 * n / 100000.0);
    float s = 0, c = 0;
    detail::disorder_sincos_octant(a, s, c);
    worst_sin =
        std::max(worst_sin, std::abs(static_cast<double>(s) - std::sin(static_cast<double>(a))));
    worst_cos =
        std::max(worst_cos, std::abs(static_cast<double>(c) - std::cos(static_cast<double>(a))));
  }
  EXPECT_LE(worst_sin, 1.2e-7);
  EXPECT_LE(worst_cos, 1.2e-7);
}

TEST(BoxMuller, TheKnownAnswerBlockGivesTheTextbookPairs) {
  // The block of counter 0, key 0 (6627e8d5 e169c58d bc57ac4c 9b00dbd8), by the documented
  // mapping of each pair of words: u = (top 31 bits of the first) 2^-31 + 2^-32, angle
  // 2 pi (the second) / 2^32, then sqrt(-2 ln u) (cos, sin) with libm: the single-precision
  // polynomials' pair to 4e-7 relative.
  const detail::Philox4x32 block = detail::philox4x32_10(0, 0, 0, 0, 0, 0);
  for (const int w : {0, 2}) {
    const double u = static_cast<double>(block.v[w] >> 1) * 0x1.0p-31 + 0x1.0p-32;
    const double angle = 2 * std::numbers::pi * static_cast<double>(block.v[w + 1]) * 0x1.0p-32;
    const double radius = std::sqrt(-2.0 * std::log(u));
    const detail::NormalPair pair = detail::box_muller(block.v[w], block.v[w + 1]);
    EXPECT_NEAR(pair.first, radius * std::cos(angle), 4e-7 * radius) << "words " << w;
    EXPECT_NEAR(pair.second, radius * std::sin(angle), 4e-7 * radius) << "words " << w;
  }
}

TEST(BoxMuller, TheLargestRadiusIsBelowTheReach) {
  // The smallest uniform, 2^-32: radius sqrt(64 ln 2) = 6.66, under kDisorderReachInSigmas.
  const detail::NormalPair pair = detail::box_muller(0u, 0u);
  EXPECT_NEAR(pair.first, std::sqrt(64 * std::numbers::ln2), 1e-6);
  EXPECT_EQ(pair.second, 0.0);
  EXPECT_LT(pair.first, detail::kDisorderReachInSigmas);
  EXPECT_EQ(detail::box_muller(0xFFFFFFFFu, 0u).first, 0.0);  // u = 1
}

TEST(SiteRandom, FollowsTheDocumentedBlocks) {
  // 2D: site (i, k) takes block (i, floor(k / 2), 0, 0), words (0, 1) for even k and (2, 3)
  // for odd k, as (y, x); its redraws blocks (i, k, 0, 1 + j), four normals each. 3D: block
  // (i, k, m, 0), words (0, 1) as (y, z) and the first of (2, 3) as x.
  const std::uint64_t key = detail::disorder_key(9, 4);
  auto block = [&](std::int64_t a, std::int64_t b, std::int64_t c, std::uint32_t d) {
    return detail::site_block(key, a, b, c, d);
  };
  auto same = [](double a, double b) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a), std::bit_cast<std::uint64_t>(b));
  };
  for (const std::int64_t k : {-7, -6, 0, 1, 12, 13}) {
    detail::SiteRandom random(9, 4, 2, 3, k);
    const detail::Philox4x32 first = block(3, k >= 0 ? k / 2 : (k - 1) / 2, 0, 0);
    const int w = (k % 2 == 0) ? 0 : 2;
    const detail::NormalPair yx = detail::box_muller(first.v[w], first.v[w + 1]);
    same(random.normal(), yx.first);
    same(random.normal(), yx.second);
    for (std::uint32_t j = 0; j < 2; ++j) {
      const detail::Philox4x32 redraw = block(3, k, 0, 1 + j);
      for (const int v : {0, 2}) {
        const detail::NormalPair pair = detail::box_muller(redraw.v[v], redraw.v[v + 1]);
        same(random.normal(), pair.first);
        same(random.normal(), pair.second);
      }
    }
  }
  detail::SiteRandom random(9, 4, 3, -2, 5, -1);
  const detail::Philox4x32 first = block(-2, 5, -1, 0);
  const detail::NormalPair yz = detail::box_muller(first.v[0], first.v[1]);
  same(random.normal(), yz.first);
  same(random.normal(), yz.second);
  same(random.normal(), detail::box_muller(first.v[2], first.v[3]).first);
  const detail::Philox4x32 redraw = block(-2, 5, -1, 1);
  same(random.normal(), detail::box_muller(redraw.v[0], redraw.v[1]).first);
}

/// n normals of SiteRandom: the first `per_site` of every site (i, k) of a square of sites.
std::vector<double> site_normals(std::uint64_t seed, std::uint64_t realization, int side,
                                 int per_site, std::int64_t di = 0, std::int64_t dk = 0) {
  std::vector<double> out;
  out.reserve(static_cast<std::size_t>(side) * side * per_site);
  for (int i = 0; i < side; ++i) {
    for (int k = 0; k < side; ++k) {
      detail::SiteRandom random(seed, realization, 2, i + di, k - side / 2 + dk);
      for (int q = 0; q < per_site; ++q) out.push_back(random.normal());
    }
  }
  return out;
}

TEST(SiteRandom, NormalsHaveTheMomentsAndTailsOfNZeroOne) {
  const std::vector<double> x = site_normals(2024, 0, 2000, 2);  // 8e6 deviates
  double s1 = 0, s2 = 0, s3 = 0, s4 = 0, t3 = 0, t4 = 0;
  for (const double v : x) {
    s1 += v, s2 += v * v, s3 += v * v * v, s4 += v * v * v * v;
    t3 += std::abs(v) > 3.0 ? 1 : 0;
    t4 += std::abs(v) > 4.0 ? 1 : 0;
  }
  const double n = static_cast<double>(x.size());
  // Five standard errors of each estimator under N(0, 1): var x^k = E x^2k - (E x^k)^2 over n.
  EXPECT_NEAR(s1 / n, 0.0, 5.0 * std::sqrt(1.0 / n));
  EXPECT_NEAR(s2 / n, 1.0, 5.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(s3 / n, 0.0, 5.0 * std::sqrt(15.0 / n));
  EXPECT_NEAR(s4 / n, 3.0, 5.0 * std::sqrt(96.0 / n));
  const double p3 = std::erfc(3.0 / std::sqrt(2.0)), p4 = std::erfc(4.0 / std::sqrt(2.0));
  EXPECT_NEAR(t3 / n, p3, 5.0 * std::sqrt(p3 / n));  // Box-Muller's radius at small u
  EXPECT_NEAR(t4 / n, p4, 5.0 * std::sqrt(p4 / n));
}

TEST(SiteRandom, KolmogorovSmirnovAgainstTheNormalCdf) {
  // 2^20 deviates (the first three normals of 349525 sites and one more), sorted, against
  // Phi(x) = erfc(-x / sqrt 2) / 2. At significance 0.001 the critical sqrt(n) D is 1.949
  // (the Kolmogorov distribution's 0.999 quantile); a wrong angle mapping or radius moves D by
  // far more at this n.
  std::vector<double> x = site_normals(77, 5, 591, 3);
  x.resize(std::size_t{1} << 20);
  std::sort(x.begin(), x.end());
  const double n = static_cast<double>(x.size());
  double d = 0;
  for (std::size_t j = 0; j < x.size(); ++j) {
    const double cdf = 0.5 * std::erfc(-x[j] / std::numbers::sqrt2);
    const double below = static_cast<double>(j) / n, above = static_cast<double>(j + 1) / n;
    d = std::max({d, cdf - below, above - cdf});
  }
  EXPECT_LT(std::sqrt(n) * d, 1.949) << "D = " << d;
}

double correlation(const std::vector<double>& a, const std::vector<double>& b, int stride_a = 1,
                   int offset_a = 0, int stride_b = 1, int offset_b = 0) {
  double sab = 0, sa = 0, sb = 0, saa = 0, sbb = 0, n = 0;
  for (std::size_t j = 0; offset_a + j * stride_a < a.size() && offset_b + j * stride_b < b.size();
       ++j) {
    const double x = a[offset_a + j * stride_a], y = b[offset_b + j * stride_b];
    sab += x * y, sa += x, sb += y, saa += x * x, sbb += y * y, ++n;
  }
  const double cov = sab / n - sa / n * (sb / n);
  return cov / std::sqrt((saa / n - sa / n * (sa / n)) * (sbb / n - sb / n * (sb / n)));
}

TEST(SiteRandom, IndependentAcrossSeedsRealizationsSitesAndPairs) {
  // The sample correlation of independent pairs has standard error 1/sqrt(n): five of them.
  const int side = 700;  // 490000 sites, 2 normals each
  const std::vector<double> base = site_normals(11, 3, side, 2);
  const double bound = 5.0 / std::sqrt(side * side);
  EXPECT_LT(std::abs(correlation(base, site_normals(12, 3, side, 2), 2, 0, 2, 0)), bound);
  EXPECT_LT(std::abs(correlation(base, site_normals(11, 4, side, 2), 2, 0, 2, 0)), bound);
  // The neighbour along k and along i: the same normal of the next site.
  EXPECT_LT(std::abs(correlation(base, site_normals(11, 3, side, 2, 0, 1), 2, 1, 2, 1)), bound);
  EXPECT_LT(std::abs(correlation(base, site_normals(11, 3, side, 2, 1, 0), 2, 1, 2, 1)), bound);
  // The two normals of a pair (y and x of a 2D site), and their squares (Box-Muller's radius
  // is shared: x^2 and y^2 are uncorrelated only if the angle is uniform).
  EXPECT_LT(std::abs(correlation(base, base, 2, 0, 2, 1)), bound);
  std::vector<double> squares(base.size());
  std::transform(base.begin(), base.end(), squares.begin(), [](double v) { return v * v; });
  EXPECT_LT(std::abs(correlation(squares, squares, 2, 0, 2, 1)), bound);
  // The k-neighbour's squares: sites 2p and 2p + 1 share a block, one radius word each.
  std::vector<double> next = site_normals(11, 3, side, 2, 0, 1);
  std::transform(next.begin(), next.end(), next.begin(), [](double v) { return v * v; });
  EXPECT_LT(std::abs(correlation(squares, next, 2, 0, 2, 0)), bound);
}

TEST(SiteRandom, SameSiteSameBitsOtherSiteOtherBits) {
  // c shares a's block (sites -6 and -5), from its other pair of words.
  detail::SiteRandom a(7, 3, 2, 11, -5), b(7, 3, 2, 11, -5), c(7, 3, 2, 11, -6), d(7, 4, 2, 11, -5),
      e(7, 3, 3, 11, -5, 0), f(7, 3, 3, 11, -5, 1);
  const double x = a.normal();
  EXPECT_EQ(std::bit_cast<std::uint64_t>(x), std::bit_cast<std::uint64_t>(b.normal()));
  EXPECT_NE(x, c.normal());
  EXPECT_NE(x, d.normal());
  EXPECT_NE(e.normal(), f.normal());
}

/// Bitwise identity is the property under test: doubles compared by their bits.
void expect_same_bits(double a, double b, std::size_t j) {
  EXPECT_EQ(std::bit_cast<std::uint64_t>(a), std::bit_cast<std::uint64_t>(b)) << "particle " << j;
}

void expect_cloud_is_scalar_draw(int dimension, double sigma) {
  const detail::PlaneGeometry geometry(dimension);
  const detail::Lattice lattice{0.05, Vec3(0.5, 0.0, 0.0), dimension};
  const detail::Ball balls[] = {{Vec3(0.0, 0.0, 0.0), 1.0 + 8 * sigma},
                                {Vec3(0.5, 0.0, 0.0), 1.0 + 8 * sigma}};
  detail::ParticleCloud cloud;
  detail::find_cloud_sites(geometry, lattice, balls, cloud);
  ASSERT_GT(cloud.sites, 1000u);
  const detail::DisorderDraw draw{sigma, 5, 9};
  detail::displace_cloud(geometry, lattice, draw, {}, cloud);
  const bool three_d = dimension == 3;
  int redrawn = 0;
  for (std::size_t r = 0; r < cloud.runs.size(); ++r) {
    const detail::SiteRun& run = cloud.runs[r];
    for (std::int64_t n = 0; n < run.count; ++n) {
      const std::int64_t k = three_d ? run.k : run.first + n, m = three_d ? run.first + n : 0;
      const Vec3 site(lattice.coordinate(0, run.i), lattice.coordinate(1, k),
                      three_d ? lattice.coordinate(2, m) : 0.0);
      const Vec3 p = detail::displaced(geometry, lattice, draw, run.i, k, m, site);
      // The scalar reference by hand: the first draw's x, before any redraw.
      detail::SiteRandom random(draw.seed, draw.realization, dimension, run.i, k, m);
      for (int q = 0; q < dimension - 1; ++q) random.normal();
      redrawn += site.x() + sigma * random.normal() > 0.0 ? 0 : 1;
      const std::size_t j = cloud.start[r] + static_cast<std::size_t>(n);
      expect_same_bits(cloud.x[j], p.x(), j);
      expect_same_bits(cloud.y[j], p.y(), j);
      if (three_d) expect_same_bits(cloud.z[j], p.z(), j);
      EXPECT_GT(cloud.x[j], 0.0);
    }
  }
  EXPECT_GT(redrawn, 0);  // the scalar redraw path ran
}

TEST(DisplaceCloud, SimdLanesAreTheScalarDrawBitForBit2d) {
  expect_cloud_is_scalar_draw(2, 0.05);
}

TEST(DisplaceCloud, SimdLanesAreTheScalarDrawBitForBit3d) {
  expect_cloud_is_scalar_draw(3, 0.05);
}

TEST(DisplaceCloud, ReusesItsStorageAcrossRealizations) {
  const detail::PlaneGeometry geometry(2);
  const detail::Lattice lattice{0.02, Vec3(0.5, 0.0, 0.0), 2};
  const detail::Ball ball{Vec3(0.2, 0.0, 0.0), 1.2};
  detail::ParticleCloud cloud;
  detail::find_cloud_sites(geometry, lattice, {&ball, 1}, cloud);
  const std::vector<Field> fields = {AffineField{1.0, Vec3Param(1.0, 2.0, 0.0)}};
  detail::displace_cloud(geometry, lattice, {0.02, 1, 0}, fields, cloud);
  const double* x = cloud.x.data();
  const double* phi = cloud.phi[0].data();
  const double first_x = cloud.x[0];
  detail::displace_cloud(geometry, lattice, {0.02, 1, 1}, fields, cloud);
  EXPECT_EQ(cloud.x.data(), x);  // no allocation for the next realization
  EXPECT_EQ(cloud.phi[0].data(), phi);
  EXPECT_NE(cloud.x[0], first_x);
  const std::size_t j = cloud.size() / 2;
  EXPECT_NEAR(cloud.phi[0][j], 1.0 + cloud.x[j] + 2.0 * cloud.y[j], 1e-15);
}

}  // namespace
}  // namespace sphbim::test
