#include "numerics/disorder.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>

namespace sphbim::detail {

namespace {

// The draw's floating-point steps, always inlined into the SIMD loop of first_draw and into
// the scalar SiteRandom: one definition, one translation unit, one set of flags.

/// ln u for u in [2^-52, 1]: u = 2^e m with m in [1/sqrt 2, sqrt 2), ln m = 2 atanh s with
/// s = (m - 1)/(m + 1), |s| <= 0.1716, by its series to s^19 (truncation below 1e-17); the
/// result is within 4e-16 of ln u. Bit manipulation instead of frexp, and the exponent turned
/// into a double by the 2^52 trick, so the loop vectorises without int64 -> double conversions
/// (SSE2 has none).
[[gnu::always_inline]] inline double log_lanes(double u) {
  const std::uint64_t bits = std::bit_cast<std::uint64_t>(u);
  const std::uint64_t mantissa = bits & 0x000FFFFFFFFFFFFFull;
  double m = std::bit_cast<double>(mantissa | 0x3FF0000000000000ull);
  // 2^52 + biased exponent, exactly; minus 2^52 + 1023 is the exponent.
  double e = std::bit_cast<double>(0x4330000000000000ull | (bits >> 52)) - 4503599627371519.0;
  // m > sqrt 2: m / 2 (its exponent less one, exact) and e + 1. Masks, not branches: GCC does
  // not if-convert the pair, and a branch keeps the loop from vectorising. The test is on the
  // mantissa bits, m > sqrt 2 exactly when they exceed sqrt 2's (0x6A09E667F3BCD), as the
  // carry into bit 52 of their sum with 2^52 - 1 - 0x6A09E667F3BCD: SSE2 has no 64-bit compare.
  const std::uint64_t high = 0 - ((mantissa + (0x000FFFFFFFFFFFFFull - 0x6A09E667F3BCDull)) >> 52);
  m = std::bit_cast<double>(std::bit_cast<std::uint64_t>(m) - (high & (1ull << 52)));
  e += std::bit_cast<double>(high & std::bit_cast<std::uint64_t>(1.0));
  const double s = (m - 1.0) / (m + 1.0);  // m - 1 is exact (Sterbenz): no cancellation
  const double t = s * s;
  double p = 1.0 / 19.0;
  p = p * t + 1.0 / 17.0;
  p = p * t + 1.0 / 15.0;
  p = p * t + 1.0 / 13.0;
  p = p * t + 1.0 / 11.0;
  p = p * t + 1.0 / 9.0;
  p = p * t + 1.0 / 7.0;
  p = p * t + 1.0 / 5.0;
  p = p * t + 1.0 / 3.0;
  const double ln_m = 2.0 * s + 2.0 * s * (t * p);
  // ln 2 split (fdlibm): e ln2_hi is exact for |e| < 2^11, so e ln 2 loses nothing.
  return e * 6.93147180369123816490e-01 + (e * 1.90821492927058770002e-10 + ln_m);
}

/// sin and cos of a in [0, pi/4] by their Taylor series to a^15 and a^16 (truncation below
/// 5e-17; within 3e-16 of the exact values).
[[gnu::always_inline]] inline void sincos_lanes(double a, double& s, double& c) {
  const double t = a * a;
  double ps = -1.0 / 1307674368000.0;  // -1/15!
  ps = ps * t + 1.0 / 6227020800.0;
  ps = ps * t - 1.0 / 39916800.0;
  ps = ps * t + 1.0 / 362880.0;
  ps = ps * t - 1.0 / 5040.0;
  ps = ps * t + 1.0 / 120.0;
  ps = ps * t - 1.0 / 6.0;
  s = a + a * (t * ps);
  double pc = 1.0 / 20922789888000.0;  // 1/16!
  pc = pc * t - 1.0 / 87178291200.0;
  pc = pc * t + 1.0 / 479001600.0;
  pc = pc * t - 1.0 / 3628800.0;
  pc = pc * t + 1.0 / 40320.0;
  pc = pc * t - 1.0 / 720.0;
  pc = pc * t + 1.0 / 24.0;
  pc = pc * t - 0.5;
  c = 1.0 + t * pc;
}

/// Two independent standard normals from one block by Box-Muller: radius sqrt(-2 ln u) with
/// u = 1 - (52 random bits) 2^-52 in [2^-52, 1] (never 0: the radius is at most 8.49, beyond
/// the 8 sigma of kDisorderReachInSigmas), angle 2 pi (32 random bits) 2^-32 from its octant
/// (3 bits) and the fraction in it (29 bits), odd octants reflected so the polynomial only
/// sees [0, pi/4]. v[3] is not used.
[[gnu::always_inline]] inline NormalPair box_muller_lanes(const Philox4x32& block) {
  const std::uint64_t high52 = ((static_cast<std::uint64_t>(block.v[0]) << 32) | block.v[1]) >> 12;
  // [1, 2) from the mantissa; 2 - it is exact.
  const double u = 2.0 - std::bit_cast<double>(0x3FF0000000000000ull | high52);
  const double radius = std::sqrt(-2.0 * log_lanes(u));
  const std::uint32_t octant = block.v[2] >> 29;
  const std::int32_t fraction = static_cast<std::int32_t>(block.v[2] & 0x1FFFFFFFu);
  // In units of 2^-29 of an octant: 2^29 - fraction is the reflection, exact (masks: see
  // log_lanes).
  const std::int32_t odd = -static_cast<std::int32_t>(octant & 1u);
  const double g = static_cast<double>(fraction + (odd & ((std::int32_t{1} << 29) - 2 * fraction)));
  double s = 0, c = 0;
  sincos_lanes(g * (0x1.0p-29 * 0.78539816339744830962), s, c);
  // Octants 1, 2, 5 and 6 swap sin and cos.
  const std::uint64_t swap = 0 - static_cast<std::uint64_t>((octant ^ (octant >> 1)) & 1u);
  const std::uint64_t s_bits = std::bit_cast<std::uint64_t>(s),
                      c_bits = std::bit_cast<std::uint64_t>(c);
  const std::uint64_t sin_abs = (s_bits & ~swap) | (c_bits & swap);
  const std::uint64_t cos_abs = (c_bits & ~swap) | (s_bits & swap);
  // Sign bits: sin < 0 in octants 4-7, cos < 0 in octants 2-5.
  const std::uint64_t sin_sign = static_cast<std::uint64_t>(octant >> 2) << 63;
  const std::uint64_t cos_sign = static_cast<std::uint64_t>(((octant + 2) >> 2) & 1u) << 63;
  const double sin_phi = std::bit_cast<double>(sin_abs ^ sin_sign);
  const double cos_phi = std::bit_cast<double>(cos_abs ^ cos_sign);
  return {radius * cos_phi, radius * sin_phi};
}

}  // namespace

NormalPair box_muller(const Philox4x32& block) {
  return box_muller_lanes(block);
}
Scalar disorder_log(Scalar u) {
  return log_lanes(u);
}
void disorder_sincos_octant(Scalar a, Scalar& s, Scalar& c) {
  sincos_lanes(a, s, c);
}

Scalar SiteRandom::normal() {
  if ((index_ & 1u) == 0) pair_ = box_muller_lanes(site_block(key_, i_, k_, m_, index_ / 2));
  return (index_++ & 1u) == 0 ? pair_.first : pair_.second;
}

Vec3 displaced(const WallGeometry& geometry, const Lattice& lattice, const DisorderDraw& draw,
               std::int64_t i, std::int64_t k, std::int64_t m, const Vec3& site) {
  const bool three_d = lattice.dimension == 3;
  SiteRandom random(draw.seed, draw.realization, i, k, three_d ? m : 0);
  auto draw_all = [&] {
    Vec3 p = site;
    p.y() += draw.sigma * random.normal();
    if (three_d) p.z() += draw.sigma * random.normal();
    p.x() += draw.sigma * random.normal();
    return p;
  };
  Vec3 p = draw_all();
  const bool half_space = geometry.is_half_space();
  for (int draws = 1; !geometry.contains(p); ++draws) {
    if (draws == kMaxDraws) return site;
    if (half_space) {
      p.x() = site.x() + draw.sigma * random.normal();
    } else {
      p = draw_all();
    }
  }
  return p;
}

namespace {

/// The first draw of every site of a run into x, y[, z]: the normals of SiteRandom, in SIMD
/// lanes over the run (each lane its own site's counter; GCC's -O3 vectoriser does it, even for
/// SSE2, since the loop has no branch and no int64 <-> double conversion). The run's index goes
/// as a 32-bit integer, whose conversion to double SSE2 has; the double is the same, so the
/// coordinate is lattice.coordinate's to the bit.
void first_draw(const Lattice& lattice, const DisorderDraw& draw, std::uint64_t key,
                const SiteRun& run, Scalar* x, Scalar* y, Scalar* z) {
  const Scalar sigma = draw.sigma, h = lattice.h;
  const auto first = static_cast<std::int32_t>(run.first);
  const auto count = static_cast<std::int32_t>(run.count);
  if (lattice.dimension == 2) {
    const Scalar xs = lattice.coordinate(0, run.i), offset = lattice.offset[1];
    for (std::int32_t n = 0; n < count; ++n) {
      const std::int32_t k = first + n;
      const NormalPair normals = box_muller_lanes(site_block(key, run.i, k, 0, 0));
      y[n] = (static_cast<Scalar>(k) + offset) * h + sigma * normals.first;
      x[n] = xs + sigma * normals.second;
    }
    return;
  }
  const Scalar xs = lattice.coordinate(0, run.i), ys = lattice.coordinate(1, run.k);
  const Scalar offset = lattice.offset[2];
  for (std::int32_t n = 0; n < count; ++n) {
    const std::int32_t m = first + n;
    const NormalPair yz = box_muller_lanes(site_block(key, run.i, run.k, m, 0));
    const NormalPair x_ = box_muller_lanes(site_block(key, run.i, run.k, m, 1));
    y[n] = ys + sigma * yz.first;
    z[n] = (static_cast<Scalar>(m) + offset) * h + sigma * yz.second;
    x[n] = xs + sigma * x_.first;
  }
}

/// Whether every x[n], n < count, is > 0 (NaN is not).
bool none_outside_half_space(const Scalar* x, std::int64_t count) {
  bool outside = false;
  for (std::int64_t n = 0; n < count; ++n) outside |= !(x[n] > 0.0);
  return !outside;
}

bool fits_in_32_bits(const SiteRun& run) {
  constexpr std::int64_t kMax = INT32_MAX;
  return run.first >= -kMax && run.count <= kMax && run.first + run.count <= kMax;
}

}  // namespace

void find_cloud_sites(const WallGeometry& geometry, const Lattice& lattice,
                      std::span<const Ball> balls, ParticleCloud& cloud) {
  geometry.site_runs(lattice, balls, cloud.runs);
  cloud.start.clear();
  cloud.sites = 0;
  for (const SiteRun& run : cloud.runs) {
    cloud.start.push_back(cloud.sites);
    cloud.sites += static_cast<std::size_t>(run.count);
  }
}

void displace_cloud(const WallGeometry& geometry, const Lattice& lattice, const DisorderDraw& draw,
                    const std::vector<Field>& fields, ParticleCloud& cloud) {
  const bool three_d = lattice.dimension == 3;
  // resize to the size of the last realization: no allocation after the first.
  cloud.x.resize(cloud.sites);
  cloud.y.resize(cloud.sites);
  cloud.z.resize(three_d ? cloud.sites : 0);
  const std::uint64_t key = disorder_key(draw.seed, draw.realization);
  const bool half_space = geometry.is_half_space();
  for (std::size_t r = 0; r < cloud.runs.size(); ++r) {
    const SiteRun& run = cloud.runs[r];
    const std::size_t j0 = cloud.start[r];
    Scalar* const x = cloud.x.data() + j0;
    Scalar* const y = cloud.y.data() + j0;
    Scalar* const z = three_d ? cloud.z.data() + j0 : nullptr;
    // 1. Every site's first draw in SIMD lanes (a site index beyond 32 bits, which no lattice
    // in memory reaches, goes the scalar way below).
    const bool lanes = fits_in_32_bits(run);
    if (lanes) {
      first_draw(lattice, draw, key, run, x, y, z);
      // Most runs of the half space have no particle outside (a vectorised test, 20% of the
      // draw's time saved against testing each particle in the loop below).
      if (half_space && none_outside_half_space(x, run.count)) continue;
    }
    // 2. The particles outside the fluid (a few near the wall) redraw, scalar: displaced()
    // repeats their first draw bit for bit and goes on from there.
    for (std::int64_t n = 0; n < run.count; ++n) {
      // The run's last axis is y in 2D, z in 3D.
      const std::int64_t k = three_d ? run.k : run.first + n, m = three_d ? run.first + n : 0;
      if (lanes) {
        const bool inside =
            half_space ? x[n] > 0.0 : geometry.contains(Vec3(x[n], y[n], three_d ? z[n] : 0.0));
        if (inside) continue;
      }
      const Vec3 site(lattice.coordinate(0, run.i), lattice.coordinate(1, k),
                      three_d ? lattice.coordinate(2, m) : 0.0);
      const Vec3 p = displaced(geometry, lattice, draw, run.i, k, m, site);
      x[n] = p.x();
      y[n] = p.y();
      if (three_d) z[n] = p.z();
    }
  }
  // 3. phi_j depends on the particle only: once per realization and field, shared by the
  // probes.
  cloud.phi.resize(fields.size());
  for (std::size_t c = 0; c < fields.size(); ++c) {
    std::vector<Scalar>& phi = cloud.phi[c];
    phi.resize(cloud.size());
    std::visit(
        [&](const auto& f) {
          if (three_d) {
#pragma omp simd
            for (std::size_t i = 0; i < phi.size(); ++i)
              phi[i] = f.value(cloud.x[i], cloud.y[i], cloud.z[i]);
          } else {
#pragma omp simd
            for (std::size_t i = 0; i < phi.size(); ++i) phi[i] = f.value(cloud.x[i], cloud.y[i]);
          }
        },
        fields[c]);
  }
}

void stretches_within(const Lattice& lattice, const ParticleCloud& cloud, const Vec3& x,
                      Scalar reach, std::vector<Stretch>& out) {
  out.clear();
  const Ball ball{x, reach};
  const bool three_d = lattice.dimension == 3;
  for (std::size_t r = 0; r < cloud.runs.size(); ++r) {
    const SiteRun& run = cloud.runs[r];
    const Scalar u = lattice.coordinate(0, run.i) - x.x();
    Scalar across2 = u * u, half2 = (reach - u) * (reach + u);
    if (three_d) {
      const Scalar v = lattice.coordinate(1, run.k) - x.y();
      across2 += v * v;
      half2 -= v * v;
    }
    if (!(half2 > 0.0)) continue;
    std::int64_t first = 0, last = -1;
    if (!indices_in_ball(lattice, ball, across2, std::sqrt(half2), first, last)) continue;
    first = std::max(first, run.first);
    last = std::min(last, run.first + run.count - 1);
    if (first > last) continue;
    // Most of a run within reach: the whole run, which joins its neighbours into one long
    // stretch (one SIMD loop instead of many short ones; the particles beyond the support
    // weigh 0). A run much longer than the probe's chord keeps only its part.
    if (2 * (last - first + 1) >= run.count) {
      first = run.first;
      last = run.first + run.count - 1;
    }
    const std::size_t offset = cloud.start[r] + static_cast<std::size_t>(first - run.first);
    if (!out.empty() && out.back().offset + static_cast<std::size_t>(out.back().count) == offset) {
      out.back().count += last - first + 1;
    } else {
      out.push_back({offset, last - first + 1});
    }
  }
}

}  // namespace sphbim::detail
