#include "numerics/disorder.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace sphbim::detail {

namespace {

// The draw's floating-point steps, always inlined into the SIMD loop of first_draw and into
// the scalar SiteRandom: one definition, one translation unit, one set of flags.

/// ln u for u in [2^-32, 1] (the single-precision Box-Muller's uniforms): u = 2^e m with m in
/// [1/sqrt 2, sqrt 2), ln m = 2 atanh s with s = (m - 1)/(m + 1), |s| <= 0.1716, by its series to
/// s^9 (truncation below 3e-9); the result is within 2e-7 relative of ln u. Bit manipulation
/// instead of frexp, so the loop vectorises.
[[gnu::always_inline]] inline float log_lanes(float u) {
  const std::uint32_t bits = std::bit_cast<std::uint32_t>(u);
  const std::uint32_t mantissa = bits & 0x007FFFFFu;
  float m = std::bit_cast<float>(mantissa | 0x3F800000u);
  // m > sqrt 2: m / 2 (its exponent less one, exact) and e + 1. Masks, not branches: a branch
  // keeps the loop from vectorising. m > sqrt 2 exactly when the mantissa bits exceed sqrt 2's
  // (0x3504F3): the carry into bit 23 of their sum with 2^23 - 1 - 0x3504F3.
  const std::uint32_t high = 0u - ((mantissa + (0x007FFFFFu - 0x3504F3u)) >> 23);
  m = std::bit_cast<float>(std::bit_cast<std::uint32_t>(m) - (high & (1u << 23)));
  const float e = static_cast<float>(static_cast<std::int32_t>(bits >> 23) - 127 +
                                     static_cast<std::int32_t>(high & 1u));
  const float s = (m - 1.0f) / (m + 1.0f);  // m - 1 is exact (Sterbenz): no cancellation
  const float t = s * s;
  float p = 1.0f / 9.0f;
  p = p * t + 1.0f / 7.0f;
  p = p * t + 1.0f / 5.0f;
  p = p * t + 1.0f / 3.0f;
  const float ln_m = 2.0f * s + 2.0f * s * (t * p);
  // ln 2 split (fdlibm's logf): e ln2_hi is exact for |e| < 2^7, so e ln 2 loses nothing.
  return e * 6.9313812256e-01f + (e * 9.0580006145e-06f + ln_m);
}

/// sin and cos of a in [0, pi/4] by their Taylor series to a^9 and a^10 (truncation below
/// 2e-9; within 1.2e-7 of the exact values).
[[gnu::always_inline]] inline void sincos_lanes(float a, float& s, float& c) {
  const float t = a * a;
  float ps = 1.0f / 362880.0f;  // 1/9!
  ps = ps * t - 1.0f / 5040.0f;
  ps = ps * t + 1.0f / 120.0f;
  ps = ps * t - 1.0f / 6.0f;
  s = a + a * (t * ps);
  float pc = -1.0f / 3628800.0f;  // -1/10!
  pc = pc * t + 1.0f / 40320.0f;
  pc = pc * t - 1.0f / 720.0f;
  pc = pc * t + 1.0f / 24.0f;
  pc = pc * t - 0.5f;
  c = 1.0f + t * pc;
}

/// Two independent standard normals from two 32-bit words by Box-Muller: radius sqrt(-2 ln u)
/// with u = (top 31 bits of the radius word) 2^-31 + 2^-32 in float, which rounds it to 24 bits
/// in [2^-32, 1] (never 0: the radius is at most 6.67), angle 2 pi (angle word) 2^-32 from its
/// octant (3 bits) and the fraction in it (29 bits, rounded to a float's 24), odd octants
/// reflected so the polynomial only sees [0, pi/4]. The roundings move a normal by a few parts
/// in 10^8, far below any statistic a sweep estimates. The products radius x
/// cos and radius x sin are taken in double, where the product of two floats is exact.
[[gnu::always_inline]] inline NormalPair box_muller_lanes(std::uint32_t radius_word,
                                                          std::uint32_t angle_word) {
  const float u =
      static_cast<float>(static_cast<std::int32_t>(radius_word >> 1)) * 0x1.0p-31f + 0x1.0p-32f;
  const float radius = std::sqrt(-2.0f * log_lanes(u));
  const std::uint32_t octant = angle_word >> 29;
  const std::int32_t fraction = static_cast<std::int32_t>(angle_word & 0x1FFFFFFFu);
  // In units of 2^-29 of an octant: 2^29 - fraction is the reflection, an exact integer before
  // its conversion (masks: see log_lanes).
  const std::int32_t odd = -static_cast<std::int32_t>(octant & 1u);
  const float g = static_cast<float>(fraction + (odd & ((std::int32_t{1} << 29) - 2 * fraction)));
  float s = 0, c = 0;
  sincos_lanes(g * (0x1.0p-29f * 0.785398163397448f), s, c);
  // Octants 1, 2, 5 and 6 swap sin and cos.
  const std::uint32_t swap = 0u - ((octant ^ (octant >> 1)) & 1u);
  const std::uint32_t s_bits = std::bit_cast<std::uint32_t>(s),
                      c_bits = std::bit_cast<std::uint32_t>(c);
  const std::uint32_t sin_abs = (s_bits & ~swap) | (c_bits & swap);
  const std::uint32_t cos_abs = (c_bits & ~swap) | (s_bits & swap);
  // Sign bits: sin < 0 in octants 4-7, cos < 0 in octants 2-5.
  const std::uint32_t sin_sign = (octant >> 2) << 31;
  const std::uint32_t cos_sign = (((octant + 2) >> 2) & 1u) << 31;
  const auto r = static_cast<Scalar>(radius);
  return {r * static_cast<Scalar>(std::bit_cast<float>(cos_abs ^ cos_sign)),
          r * static_cast<Scalar>(std::bit_cast<float>(sin_abs ^ sin_sign))};
}

/// Philox4x32-10 of kPhiloxLanes counters at once (disorder.hpp). GCC vectorises
/// philox4x32_10 with each 32-bit word in a 64-bit lane, eight blocks to a 512-bit register;
/// AVX-512's intrinsics hold sixteen, the products of the even and the odd lanes shuffled into
/// their high and low words: 1.6x faster in a loop of Philox alone. Integer operations, the same
/// bits either way.
[[gnu::always_inline]] inline void philox_lanes(std::uint32_t c0, std::uint32_t c1,
                                                std::uint32_t c2, std::uint32_t c3, int along,
                                                std::uint64_t key,
                                                std::uint32_t (&out)[4][kPhiloxLanes]) {
#if defined(__AVX512F__)
  static_assert(kPhiloxLanes == 16);
  const __m512i lane = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  const __m512i zero = _mm512_setzero_si512();
  __m512i w0 = _mm512_set1_epi32(static_cast<int>(c0));
  __m512i w1 = _mm512_add_epi32(_mm512_set1_epi32(static_cast<int>(c1)), along == 1 ? lane : zero);
  __m512i w2 = _mm512_add_epi32(_mm512_set1_epi32(static_cast<int>(c2)), along == 2 ? lane : zero);
  __m512i w3 = _mm512_set1_epi32(static_cast<int>(c3));
  const __m512i m0 = _mm512_set1_epi32(static_cast<int>(0xD2511F53u));
  const __m512i m1 = _mm512_set1_epi32(static_cast<int>(0xCD9E8D57u));
  // Word 2j + 1 of the 64-bit products of the even lanes, interleaved with those of the odd
  // lanes: the high words in lane order; the low ones likewise.
  const __m512i high = _mm512_setr_epi32(1, 17, 3, 19, 5, 21, 7, 23, 9, 25, 11, 27, 13, 29, 15, 31);
  const __m512i low = _mm512_setr_epi32(0, 16, 2, 18, 4, 20, 6, 22, 8, 24, 10, 26, 12, 28, 14, 30);
  auto k0 = static_cast<std::uint32_t>(key), k1 = static_cast<std::uint32_t>(key >> 32);
  for (int round = 0; round < 10; ++round) {
    // The zero-masked forms with every lane kept: GCC 12 warns that the plain forms' own
    // _mm512_undefined_epi32() is used uninitialized (its bug 105593).
    const __mmask8 all = 0xFF;
    const __m512i even0 = _mm512_maskz_mul_epu32(all, w0, m0);
    const __m512i odd0 = _mm512_maskz_mul_epu32(all, _mm512_maskz_srli_epi64(all, w0, 32), m0);
    const __m512i even1 = _mm512_maskz_mul_epu32(all, w2, m1);
    const __m512i odd1 = _mm512_maskz_mul_epu32(all, _mm512_maskz_srli_epi64(all, w2, 32), m1);
    const __m512i hi0 = _mm512_permutex2var_epi32(even0, high, odd0);
    const __m512i lo0 = _mm512_permutex2var_epi32(even0, low, odd0);
    const __m512i hi1 = _mm512_permutex2var_epi32(even1, high, odd1);
    const __m512i lo1 = _mm512_permutex2var_epi32(even1, low, odd1);
    // 0x96: the xor of the three operands.
    w0 = _mm512_ternarylogic_epi32(hi1, w1, _mm512_set1_epi32(static_cast<int>(k0)), 0x96);
    w2 = _mm512_ternarylogic_epi32(hi0, w3, _mm512_set1_epi32(static_cast<int>(k1)), 0x96);
    w1 = lo1;
    w3 = lo0;
    k0 += 0x9E3779B9u;
    k1 += 0xBB67AE85u;
  }
  _mm512_storeu_si512(out[0], w0);
  _mm512_storeu_si512(out[1], w1);
  _mm512_storeu_si512(out[2], w2);
  _mm512_storeu_si512(out[3], w3);
#else
  for (int n = 0; n < kPhiloxLanes; ++n) {
    const auto step = static_cast<std::uint32_t>(n);
    const Philox4x32 block =
        philox4x32_10(c0, c1 + (along == 1 ? step : 0u), c2 + (along == 2 ? step : 0u), c3,
                      static_cast<std::uint32_t>(key), static_cast<std::uint32_t>(key >> 32));
    for (int w = 0; w < 4; ++w) out[w][n] = block.v[w];
  }
#endif
}

/// The first draw's normals of a 2D site (i, k): (y, x), its half of the block of its pair.
[[gnu::always_inline]] inline NormalPair first_normals_2d(std::uint64_t key, std::int64_t i,
                                                          std::int64_t k) {
  const Philox4x32 block = site_block(key, i, k >> 1, 0, 0);  // >> floors negative k
  return (k & 1) == 0 ? box_muller_lanes(block.v[0], block.v[1])
                      : box_muller_lanes(block.v[2], block.v[3]);
}

}  // namespace

NormalPair box_muller(std::uint32_t radius_word, std::uint32_t angle_word) {
  return box_muller_lanes(radius_word, angle_word);
}
float disorder_log(float u) {
  return log_lanes(u);
}
void disorder_sincos_octant(float a, float& s, float& c) {
  sincos_lanes(a, s, c);
}
void philox4x32_10_lanes(std::uint32_t c0, std::uint32_t c1, std::uint32_t c2, std::uint32_t c3,
                         int along, std::uint64_t key, std::uint32_t (&out)[4][kPhiloxLanes]) {
  philox_lanes(c0, c1, c2, c3, along, key, out);
}

SiteRandom::SiteRandom(std::uint64_t seed, std::uint64_t realization, int dimension, std::int64_t i,
                       std::int64_t k, std::int64_t m)
    : key_(disorder_key(seed, realization)), i_(i), k_(k), m_(dimension == 3 ? m : 0) {
  if (dimension == 3) {
    const Philox4x32 block = site_block(key_, i, k, m, 0);
    const NormalPair yz = box_muller_lanes(block.v[0], block.v[1]);
    normals_[0] = yz.first;
    normals_[1] = yz.second;
    normals_[2] = box_muller_lanes(block.v[2], block.v[3]).first;
    size_ = 3;
  } else {
    const NormalPair yx = first_normals_2d(key_, i, k);
    normals_[0] = yx.first;
    normals_[1] = yx.second;
    size_ = 2;
  }
}

SiteRandom SiteRandom::after_first_draw(std::uint64_t seed, std::uint64_t realization,
                                        std::int64_t i, std::int64_t k, std::int64_t m) {
  return SiteRandom(disorder_key(seed, realization), i, k, m);
}

Scalar SiteRandom::normal() {
  if (next_ == size_) {
    const Philox4x32 block = site_block(key_, i_, k_, m_, next_block_++);
    const NormalPair a = box_muller_lanes(block.v[0], block.v[1]);
    const NormalPair b = box_muller_lanes(block.v[2], block.v[3]);
    normals_[0] = a.first;
    normals_[1] = a.second;
    normals_[2] = b.first;
    normals_[3] = b.second;
    next_ = 0;
    size_ = 4;
  }
  return normals_[next_++];
}

namespace {

/// The site displaced by the next normals of `random`, in the draw's order: y, (3D) z, x.
Vec3 drawn_about(const Vec3& site, bool three_d, Scalar sigma, SiteRandom& random) {
  Vec3 p = site;
  p.y() += sigma * random.normal();
  if (three_d) p.z() += sigma * random.normal();
  p.x() += sigma * random.normal();
  return p;
}

/// The particle of a site's first draw p, redrawn while it is outside the fluid by the normals
/// that follow in `random` (the header's rule).
Vec3 redrawn_into_the_fluid(const WallGeometry& geometry, bool three_d, Scalar sigma,
                            const Vec3& site, Vec3 p, SiteRandom& random) {
  const bool half_space = geometry.is_half_space();
  for (int draws = 1; !geometry.contains(p); ++draws) {
    if (draws == kMaxDraws) return site;
    if (half_space) {
      p.x() = site.x() + sigma * random.normal();
    } else {
      p = drawn_about(site, three_d, sigma, random);
    }
  }
  return p;
}

}  // namespace

Vec3 displaced(const WallGeometry& geometry, const Lattice& lattice, const DisorderDraw& draw,
               std::int64_t i, std::int64_t k, std::int64_t m, const Vec3& site) {
  const bool three_d = lattice.dimension == 3;
  SiteRandom random(draw.seed, draw.realization, lattice.dimension, i, k, m);
  const Vec3 p = drawn_about(site, three_d, draw.sigma, random);
  return redrawn_into_the_fluid(geometry, three_d, draw.sigma, site, p, random);
}

namespace {

/// Sites (2D: pairs of sites) drawn at once, into a buffer: a multiple of every SIMD width, so the
/// loop over them has no scalar remainder (which, a site costing tens of nanoseconds there, took
/// more than the vector loop over a run of a hundred sites). The lanes beyond the run are drawn
/// and dropped.
constexpr std::int32_t kDrawChunk = kPhiloxLanes;

/// The first draw of every site of a run into x, y[, z]: the normals of SiteRandom, in SIMD
/// lanes (each lane its own block's counter; GCC's -O3 vectoriser does it, even for SSE2, since
/// the loop has no branch and no int64 <-> double conversion). In 2D a lane makes the pair of
/// sites (2p, 2p + 1), and a run that starts on an odd site drops its pair's even one. The run's
/// indices go as 32-bit integers, whose conversion to double SSE2 has; the double is the same,
/// so the coordinate is lattice.coordinate's to the bit.
void first_draw(const Lattice& lattice, const DisorderDraw& draw, std::uint64_t key,
                const SiteRun& run, Scalar* x, Scalar* y, Scalar* z) {
  const Scalar sigma = draw.sigma, h = lattice.h;
  const auto first = static_cast<std::int32_t>(run.first);
  const auto count = static_cast<std::int32_t>(run.count);
  Scalar bx[2 * kDrawChunk], by[2 * kDrawChunk], bz[kDrawChunk];
  alignas(64) std::uint32_t words[4][kPhiloxLanes];
  if (lattice.dimension == 2) {
    const Scalar xs = lattice.coordinate(0, run.i), offset = lattice.offset[1];
    const std::int32_t first_pair = first >> 1;  // floors a negative site index
    const std::int32_t skip = first & 1;
    for (std::int32_t c = 0; 2 * c < count + skip; c += kDrawChunk) {
      philox_lanes(static_cast<std::uint32_t>(run.i), static_cast<std::uint32_t>(first_pair + c), 0,
                   0, 1, key, words);
      for (std::int32_t n = 0; n < kDrawChunk; ++n) {
        const std::int32_t p = first_pair + c + n;
        const NormalPair even = box_muller_lanes(words[0][n], words[1][n]);
        const NormalPair odd = box_muller_lanes(words[2][n], words[3][n]);
        by[2 * n] = (static_cast<Scalar>(2 * p) + offset) * h + sigma * even.first;
        bx[2 * n] = xs + sigma * even.second;
        by[2 * n + 1] = (static_cast<Scalar>(2 * p + 1) + offset) * h + sigma * odd.first;
        bx[2 * n + 1] = xs + sigma * odd.second;
      }
      // Buffer slot t is the run's site 2 c + t - skip.
      const std::int32_t begin = c == 0 ? skip : 0;
      const std::int32_t end = std::min(2 * kDrawChunk, count + skip - 2 * c);
      for (std::int32_t t = begin; t < end; ++t) {
        y[2 * c + t - skip] = by[t];
        x[2 * c + t - skip] = bx[t];
      }
    }
    return;
  }
  const Scalar xs = lattice.coordinate(0, run.i), ys = lattice.coordinate(1, run.k);
  const Scalar offset = lattice.offset[2];
  for (std::int32_t c = 0; c < count; c += kDrawChunk) {
    philox_lanes(static_cast<std::uint32_t>(run.i), static_cast<std::uint32_t>(run.k),
                 static_cast<std::uint32_t>(first + c), 0, 2, key, words);
    for (std::int32_t n = 0; n < kDrawChunk; ++n) {
      const std::int32_t m = first + c + n;
      const NormalPair yz = box_muller_lanes(words[0][n], words[1][n]);
      const NormalPair x_ = box_muller_lanes(words[2][n], words[3][n]);
      by[n] = ys + sigma * yz.first;
      bz[n] = (static_cast<Scalar>(m) + offset) * h + sigma * yz.second;
      bx[n] = xs + sigma * x_.first;
    }
    const std::int32_t end = std::min(kDrawChunk, count - c);
    for (std::int32_t t = 0; t < end; ++t) {
      y[c + t] = by[t];
      z[c + t] = bz[t];
      x[c + t] = bx[t];
    }
  }
}

/// Whether every x[n], n < count, is > 0 (NaN is not). A count, which GCC vectorises, where
/// an or of bools stayed scalar (7 % of the draw).
bool none_outside_half_space(const Scalar* x, std::int64_t count) {
  std::int64_t inside = 0;
#pragma omp simd reduction(+ : inside)
  for (std::int64_t n = 0; n < count; ++n) inside += x[n] > 0.0 ? 1 : 0;
  return inside == count;
}

bool fits_in_32_bits(const SiteRun& run) {
  // Room for the chunk's lanes beyond the run.
  constexpr std::int64_t kMax = INT32_MAX - 2 * kDrawChunk;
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
    // 2. The particles outside the fluid (a few near the wall) redraw, scalar, from the normals
    // after their first draw's (a run the lanes did not draw: displaced(), from the first).
    for (std::int64_t n = 0; n < run.count; ++n) {
      const Vec3 first(x[n], y[n], three_d ? z[n] : 0.0);  // the lanes' draw, if they drew
      if (lanes && (half_space ? first.x() > 0.0 : geometry.contains(first))) continue;
      // The run's last axis is y in 2D, z in 3D.
      const std::int64_t k = three_d ? run.k : run.first + n, m = three_d ? run.first + n : 0;
      const Vec3 site(lattice.coordinate(0, run.i), lattice.coordinate(1, k),
                      three_d ? lattice.coordinate(2, m) : 0.0);
      Vec3 p;
      if (lanes) {
        SiteRandom random = SiteRandom::after_first_draw(draw.seed, draw.realization, run.i, k, m);
        p = redrawn_into_the_fluid(geometry, three_d, draw.sigma, site, first, random);
      } else {
        p = displaced(geometry, lattice, draw, run.i, k, m, site);
      }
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
