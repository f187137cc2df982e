#pragma once
// The particle lattice of a planar-wall scene, generated only where the kernel supports of
// the probes reach. Coordinates are in the probe frame: wall at x = 0, probe line at y = 0
// (and z = 0 in 3D); sites at ((i + ox) dx, (k + oy) dx) in 2D, ((i + ox) dx, (k + oy) dx,
// (m + oz) dx) in 3D. Disorder displaces each site by sigma * N(0, 1) per
// coordinate from a counter-based generator keyed by (seed, realization, i, k), so a site's
// displacement does not depend on which other sites were generated: every probe sees the same
// realization, and the same scene and seed give the same bits.

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "sphbim/types.hpp"

namespace sphbim::detail {

struct LatticeGeometry {
  Scalar dx = 1;
  Vec3 offset = Vec3(0.5, 0.0, 0.0);
  int dimension = 2;

  /// Index range [first, last] of columns whose sites lie in (0, x_max) and within `reach`
  /// of [x_lo, x_hi]; empty when first > last.
  void column_range(Scalar x_lo, Scalar x_hi, Scalar reach, std::int64_t& first,
                    std::int64_t& last) const {
    // Sites strictly inside the fluid: (i + ox) dx > 0.
    const std::int64_t fluid_first = static_cast<std::int64_t>(std::floor(-offset.x())) + 1;
    first = std::max(fluid_first,
                     static_cast<std::int64_t>(std::floor((x_lo - reach) / dx - offset.x())));
    last = static_cast<std::int64_t>(std::ceil((x_hi + reach) / dx - offset.x()));
  }
  Scalar x(std::int64_t i) const { return (static_cast<Scalar>(i) + offset.x()) * dx; }
  Scalar y(std::int64_t k) const { return (static_cast<Scalar>(k) + offset.y()) * dx; }
  /// Row range covering |y| < half_height (may include a site on the edge; callers weigh by
  /// the kernel, which vanishes there).
  void row_range(Scalar half_height, std::int64_t& first, std::int64_t& last) const {
    first = static_cast<std::int64_t>(std::ceil(-half_height / dx - offset.y()));
    last = static_cast<std::int64_t>(std::floor(half_height / dx - offset.y()));
  }
  Scalar z(std::int64_t m) const { return (static_cast<Scalar>(m) + offset.z()) * dx; }
  /// 3D: layer range covering |z| < half_depth, as row_range does for y.
  void layer_range(Scalar half_depth, std::int64_t& first, std::int64_t& last) const {
    first = static_cast<std::int64_t>(std::ceil(-half_depth / dx - offset.z()));
    last = static_cast<std::int64_t>(std::floor(half_depth / dx - offset.z()));
  }
};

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

/// A realization of the disordered lattice around a set of probes, as structure-of-arrays so
/// the per-probe sums vectorise. Columns are contiguous: [column_start[c], column_start[c+1]).
struct ParticleCloud {
  std::vector<Scalar> x, y, z;  ///< z empty in 2D
  std::vector<Scalar> site_x;  ///< undisplaced x of each column
  std::vector<std::size_t> column_start;
  void clear() {
    x.clear();
    y.clear();
    z.clear();
    site_x.clear();
    column_start.clear();
  }
};

struct DisorderDraw {
  Scalar sigma = 0;  ///< absolute standard deviation
  std::uint64_t seed = 1;
  std::uint64_t realization = 0;
  Scalar margin = 0;  ///< sites further than R + margin from every probe are not generated
};

/// Fills `cloud` (reusing its storage) with the displaced particles of every site within
/// R + margin of the probe segment {(d, 0) : d in [d_lo, d_hi]} ({(d, 0, 0)} in 3D). A
/// displacement that would put a particle at x <= 0 (outside the fluid) has its x component
/// redrawn. Draws per site: y, then (3D) z, then x.
void generate_cloud(const LatticeGeometry& lattice, Scalar R, Scalar d_lo, Scalar d_hi,
                    const DisorderDraw& draw, ParticleCloud& cloud);

/// Number of lattice sites strictly inside the support of the probe at (d, 0) ((d, 0, 0) in 3D).
std::int64_t count_sites_in_support(const LatticeGeometry& lattice, Scalar R, Scalar d);

/// Upper bound of the sites generate_cloud would visit, to refuse a scene before any work.
Scalar estimate_cloud_sites(const LatticeGeometry& lattice, Scalar R, Scalar d_lo, Scalar d_hi,
                            Scalar margin);

/// Multiple of sigma beyond which a site is not generated: P(|N(0,1)| > 8) = 1.2e-15.
inline constexpr Scalar kDisorderReachInSigmas = 8.0;

}  // namespace sphbim::detail
