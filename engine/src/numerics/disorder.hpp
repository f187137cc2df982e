#pragma once
// Disorder of the particle lattice: every site displaced by sigma N(0, 1) per coordinate, the
// normals from a counter-based generator keyed by (seed, realization) and counted by the site.
// A site's displacement does not depend on which other sites were generated, so every probe sees
// the same realization and the same scene and seed give the same bits. The draw is written once
// for every wall: y, then (3D) z, then x; a particle outside the fluid redraws its x component
// when the fluid is the half space x > 0 (only x can bring it back), all of them otherwise, at
// most kMaxDraws times, after which it stays on its site.
//
// The generator is Philox4x32-10 (Salmon, Moraes, Dror & Shaw, "Parallel random numbers: as
// easy as 1, 2, 3", SC 2011): a keyed bijection of a 128-bit counter, so the normals of a site
// are a pure function of (key, counter) and a loop over the sites of a run computes them in SIMD
// lanes, no state carried from one site to the next. A block's four 32-bit words make two pairs
// of normals, (v0, v1) and (v2, v3), each by Box-Muller in single precision (a 32-bit word is
// the radius's uniform, another the angle), so one block serves two sites in 2D and one in 3D:
//   2D site (i, k): block (i, floor(k / 2), 0, 0), pair (v0, v1) for even k, (v2, v3) for odd k;
//   3D site (i, k, m): block (i, k, m, 0), pair (v0, v1) for y and z, the first of (v2, v3) for x;
//   the redraws of a site: blocks (i, k, m, 1 + j), j = 0, 1, ... (m = 0 in 2D), four each.
// Single precision: a normal is the exact product of a float radius and a float cosine (or
// sine), and the radius's uniform is at least 2^-32, so |N| <= 6.67 (the normal's tail beyond
// it, P = 2^-32 of the radius, is cut). Log, sin and cos
// are polynomials of + - * / and sqrt only: IEEE-exact operations give the same bits in a vector
// lane as in a scalar register, where libm's functions (or libmvec's) would differ by the ISA.
// Every floating-point step of the draw is in disorder.cpp, compiled with -ffp-contract=off: GCC
// fuses a * b + c into an FMA on an FMA-capable target (-march=native) even in ISO mode, and
// could fuse one path and not the other.

#include <bit>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "geometry/wall_geometry.hpp"
#include "sphbim/field.hpp"

namespace sphbim::detail {

/// One Philox4x32-10 block: the counter (c0, c1, c2, c3) under the key (k0, k1), ten rounds of
/// two 32 x 32 -> 64-bit multiplies, the key bumped by the Weyl constants between rounds
/// (Random123's philox4x32_R, R = 10; its known-answer vectors are the test).
struct Philox4x32 {
  std::uint32_t v[4];
};

[[gnu::always_inline]] inline Philox4x32 philox4x32_10(std::uint32_t c0, std::uint32_t c1,
                                                       std::uint32_t c2, std::uint32_t c3,
                                                       std::uint32_t k0, std::uint32_t k1) {
  constexpr std::uint64_t kM0 = 0xD2511F53u, kM1 = 0xCD9E8D57u;
  constexpr std::uint32_t kW0 = 0x9E3779B9u, kW1 = 0xBB67AE85u;
  // Unrolled, so the loop over sites that calls this has no control flow and vectorises; the
  // key's bump after the last round is not used.
#pragma GCC unroll 10
  for (int round = 0; round < 10; ++round) {
    const std::uint64_t p0 = kM0 * c0, p1 = kM1 * c2;
    const std::uint32_t hi0 = static_cast<std::uint32_t>(p0 >> 32),
                        lo0 = static_cast<std::uint32_t>(p0);
    const std::uint32_t hi1 = static_cast<std::uint32_t>(p1 >> 32),
                        lo1 = static_cast<std::uint32_t>(p1);
    c0 = hi1 ^ c1 ^ k0;
    c1 = lo1;
    c2 = hi0 ^ c3 ^ k1;
    c3 = lo0;
    k0 += kW0;
    k1 += kW1;
  }
  return {{c0, c1, c2, c3}};
}

/// Philox4x32-10 of kPhiloxLanes counters at once, the draw's SIMD loop: counter n is
/// (c0, c1 + n, c2, c3) when `along` is 1, (c0, c1, c2 + n, c3) when it is 2 (words wrap
/// modulo 2^32); out[w][n] is word w of block n, as philox4x32_10 gives it.
inline constexpr int kPhiloxLanes = 16;
void philox4x32_10_lanes(std::uint32_t c0, std::uint32_t c1, std::uint32_t c2, std::uint32_t c3,
                         int along, std::uint64_t key, std::uint32_t (&out)[4][kPhiloxLanes]);

/// Two standard normals from two 32-bit words (Box-Muller in single precision, disorder.cpp
/// says how); a normal is the exact double product of two floats.
struct NormalPair {
  Scalar first, second;
};
NormalPair box_muller(std::uint32_t radius_word, std::uint32_t angle_word);

/// ln u for u in [2^-32, 1], within 2e-7 relative (the polynomial of box_muller, for its tests).
float disorder_log(float u);
/// sin and cos of a in [0, pi/4], within 1.2e-7 (the polynomials of box_muller).
void disorder_sincos_octant(float a, float& s, float& c);

/// The Philox key of a realization: (seed, realization) mixed by splitmix64 into 64 bits, so
/// neighbouring seeds or realizations get unrelated keys.
inline std::uint64_t disorder_key(std::uint64_t seed, std::uint64_t realization) {
  auto mix = [](std::uint64_t z) {
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  };
  return mix(mix(seed ^ 0x5bf03635a1ad4f4dULL) + realization);
}

/// The block of counter (a, b, c, d) under a realization's key. The lattice indices enter as
/// 32-bit words (a lattice of more than 2^31 sites a side does not fit in memory).
[[gnu::always_inline]] inline Philox4x32 site_block(std::uint64_t key, std::int64_t a,
                                                    std::int64_t b, std::int64_t c,
                                                    std::uint32_t d) {
  return philox4x32_10(static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b),
                       static_cast<std::uint32_t>(c), d, static_cast<std::uint32_t>(key),
                       static_cast<std::uint32_t>(key >> 32));
}

/// The normals of one site in order, scalar (its first draw's, then its redraws'): the
/// reference the SIMD loop of displace_cloud matches bit for bit, and the redraws' source.
class SiteRandom {
 public:
  SiteRandom(std::uint64_t seed, std::uint64_t realization, int dimension, std::int64_t i,
             std::int64_t k, std::int64_t m = 0);
  /// A standard normal deviate: the first draw's dimension normals (y, [z,] x), then four of
  /// each redraw block.
  Scalar normal();
  /// The same site's normals from its first redraw on (the lanes drew the first): m = 0 in 2D.
  static SiteRandom after_first_draw(std::uint64_t seed, std::uint64_t realization, std::int64_t i,
                                     std::int64_t k, std::int64_t m);

 private:
  SiteRandom(std::uint64_t key, std::int64_t i, std::int64_t k, std::int64_t m)
      : key_(key), i_(i), k_(k), m_(m) {}

  std::uint64_t key_;
  std::int64_t i_, k_, m_;
  std::uint32_t next_block_ = 1;
  int next_ = 0, size_ = 0;
  Scalar normals_[4] = {};
};

/// Multiple of sigma beyond which a site is not generated: a 2D first draw moves a site at most
/// 6.67 sigma (box_muller's largest radius); after an x redraw, or in 3D, a displacement beyond
/// 8 sigma has P < 1e-13.
inline constexpr Scalar kDisorderReachInSigmas = 8.0;
inline constexpr int kMaxDraws = 64;

struct DisorderDraw {
  Scalar sigma = 0;  ///< standard deviation in units of R
  std::uint64_t seed = 1;
  std::uint64_t realization = 0;
};

/// A realization of the disordered lattice about a set of probes, as structure of arrays so the
/// per-probe sums vectorise: the particles of run r are [start[r], start[r] + runs[r].count), one
/// per site, in site order; phi[c] is field c at each particle (shared by every probe). The
/// sites (runs, start) do not depend on the realization: they are found once.
struct ParticleCloud {
  std::vector<SiteRun> runs;
  std::vector<std::size_t> start;
  std::size_t sites = 0;
  std::vector<Scalar> x, y, z;  ///< z empty in 2D
  std::vector<std::vector<Scalar>> phi;
  std::size_t size() const { return x.size(); }
};

/// Consecutive particles [offset, offset + count) of a cloud.
struct Stretch {
  std::size_t offset = 0;
  std::int64_t count = 0;
};

/// The particle of a site (i, k[, m]) at `site`, displaced as the header says.
Vec3 displaced(const WallGeometry& geometry, const Lattice& lattice, const DisorderDraw& draw,
               std::int64_t i, std::int64_t k, std::int64_t m, const Vec3& site);

/// The sites of a cloud (reusing its storage): every fluid site inside the balls (the probes'
/// supports widened by kDisorderReachInSigmas sigma).
void find_cloud_sites(const WallGeometry& geometry, const Lattice& lattice,
                      std::span<const Ball> balls, ParticleCloud& cloud);

/// One realization: the displaced particle of every site of the cloud, and each field at each
/// of them.
void displace_cloud(const WallGeometry& geometry, const Lattice& lattice, const DisorderDraw& draw,
                    const std::vector<Field>& fields, ParticleCloud& cloud);

/// Stretches of the cloud that hold every site within `reach` of x (the particles farther away
/// come from sites beyond R + 8 sigma, and cannot reach the support), adjacent ones joined: the
/// same for every realization.
void stretches_within(const Lattice& lattice, const ParticleCloud& cloud, const Vec3& x,
                      Scalar reach, std::vector<Stretch>& out);

}  // namespace sphbim::detail
