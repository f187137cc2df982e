#pragma once
// Disorder of the particle lattice: every site displaced by sigma N(0, 1) per coordinate, the
// normals from a counter-based generator keyed by (seed, realization, site). A site's
// displacement does not depend on which other sites were generated, so every probe sees the
// same realization and the same scene and seed give the same bits. The draw is written once
// for every wall: y, then (3D) z, then x; a particle outside the fluid redraws its x component
// when the fluid is the half space x > 0 (only x can bring it back), all of them otherwise, at
// most kMaxDraws times, after which it stays on its site.

#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "geometry/wall_geometry.hpp"
#include "sphbim/field.hpp"

namespace sphbim::detail {

/// Layers of the ziggurat for the standard normal (Marsaglia & Tsang 2000, with Doornik's 2005
/// ZIGNOR layout: the layer index and the abscissa come from disjoint bits of one draw).
struct Ziggurat {
  static constexpr int kLayers = 128;
  static constexpr Scalar kR = 3.442619855899;       // start of the tail
  static constexpr Scalar kV = 9.91256303526217e-3;  // area of each layer
  std::array<Scalar, kLayers + 1> x{};
  std::array<Scalar, kLayers> ratio{};
  Ziggurat() {
    Scalar f = std::exp(-0.5 * kR * kR);
    x[0] = kV / f;  // the bottom layer: rectangle plus tail
    x[1] = kR;
    x[kLayers] = 0.0;
    for (int i = 2; i < kLayers; ++i) {
      x[i] = std::sqrt(-2.0 * std::log(kV / x[i - 1] + f));
      f = std::exp(-0.5 * x[i] * x[i]);
    }
    for (int i = 0; i < kLayers; ++i) ratio[i] = x[i + 1] / x[i];
  }
};
inline const Ziggurat kZiggurat;

/// Counter-based normal deviates: a splitmix64 stream keyed by the site, ziggurat normals.
class SiteRandom {
 public:
  SiteRandom(std::uint64_t seed, std::uint64_t realization, std::int64_t i, std::int64_t k)
      : state_(mix(mix(mix(seed ^ 0x5bf03635a1ad4f4dULL) + realization) +
                   static_cast<std::uint64_t>(i) * 0xd1b54a32d192ed03ULL) ^
               static_cast<std::uint64_t>(k)) {}
  /// A 3D site (i, k, m): the 2D stream of (i, k) mixed once more with the layer, so no two
  /// sites of a 3D lattice share a stream.
  SiteRandom(std::uint64_t seed, std::uint64_t realization, std::int64_t i, std::int64_t k,
             std::int64_t m)
      : SiteRandom(seed, realization, i, k) {
    state_ = mix(state_ + static_cast<std::uint64_t>(m) * 0x8cb92ba72f3d8dd7ULL);
  }

  /// A standard normal deviate.
  Scalar normal() {
    const auto& z = kZiggurat;
    for (;;) {
      const std::uint64_t bits = next();
      const Scalar u = 2.0 * unit(bits) - 1.0;                  // bits 11..63
      const int layer = static_cast<int>(bits & 0x7F);          // bits 0..6
      if (std::abs(u) < z.ratio[layer]) return u * z.x[layer];  // inside the rectangle: ~99%
      if (layer == 0) return tail(u < 0.0);
      const Scalar x = u * z.x[layer];
      const Scalar f0 = std::exp(-0.5 * (z.x[layer] * z.x[layer] - x * x));
      const Scalar f1 = std::exp(-0.5 * (z.x[layer + 1] * z.x[layer + 1] - x * x));
      if (f1 + unit(next()) * (f0 - f1) < 1.0) return x;
    }
  }

 private:
  static std::uint64_t mix(std::uint64_t z) {
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  std::uint64_t next() { return mix(state_ += 0x632be59bd9b4e019ULL); }
  /// Uniform in [0, 1) from the top 53 bits.
  static Scalar unit(std::uint64_t bits) { return static_cast<Scalar>(bits >> 11) * 0x1.0p-53; }
  /// Marsaglia's tail beyond kR.
  Scalar tail(bool negative) {
    Scalar x = 0, y = 0;
    do {
      // 1 - unit is in (0, 1]: log never sees 0.
      x = std::log(1.0 - unit(next())) / Ziggurat::kR;
      y = std::log(1.0 - unit(next()));
    } while (-2.0 * y < x * x);
    return negative ? x - Ziggurat::kR : Ziggurat::kR - x;
  }
  std::uint64_t state_;
};

/// Multiple of sigma beyond which a site is not generated: P(|N(0,1)| > 8) = 1.2e-15.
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
