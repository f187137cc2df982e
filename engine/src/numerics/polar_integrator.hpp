#pragma once
// The one integrator of the continuous references, for every wall's section (section in
// geometry/wall_geometry.hpp), in units of R: the support is the unit disc about the probe x.
//
// Over the fluid: polar coordinates about x. The disc is cut into angular sectors at the
// directions of the ends of every piece's chord (vertices and crossings of the support circle;
// for an axial section also at theta = 0 and pi, where |sin theta| has its kink). Inside a
// sector the same pieces cross the ray from x in the same order, so the fluid part of a ray is a
// fixed alternation of intervals whose ends r(theta) = -d / (e(theta) . n) are smooth. One
// adaptive Gauss-Kronrod integration in theta runs over all sectors at once, each ray's
// intervals by adaptive Gauss-Kronrod in r.
//
// Along the wall: each piece from the foot of x, in the variable sigma = u / L (L the half chord
// of the piece's line in the disc), where the kernel's gap 1 - rho = L^2 (1 - sigma)(1 + sigma) /
// (1 + rho) is formed without cancellation near the edge of the support.
//
// The tolerance policy, the same for every integral: a first pass on the initial panels
// measures the scale, the integral of |integrand| over the whole region; the value is then
// computed to an absolute target of kReferenceTolerance times that scale (plus the round-off
// floor of the data, when the operator carries phi_i). Every piece of the computation, a ray's
// radial integral or a piece of the wall, is judged against that whole budget, never against
// itself: a ray along which the integrand vanishes (phi = x^2 - y^2 on its diagonal) or is pure
// round-off cannot stall the integral. Initial panels resolve the field: one per two radians of
// an oscillation's phase, and panels graded from the layer's thickness (w, w, 2w, 4w, ...) for an
// exponential, in r and, about the sector ends and the rays across the wave vector, in theta.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "geometry/wall_geometry.hpp"
#include "numerics/quadrature.hpp"

namespace sphbim::detail {

/// x in scientific notation, for the messages (the engine includes no I/O header).
std::string sci(Scalar x);

inline constexpr Scalar kEpsilon = 2.220446049250313e-16;

/// Requested accuracy of every reference, relative to the integral of |integrand| over its
/// region.
inline constexpr Scalar kReferenceTolerance = 1e-13;

/// How a field varies along a line of direction e, in units of R: like exp(k . e s) (a layer) or
/// like exp(i k . e s) (an oscillation); polynomial fields have k = 0.
struct FieldVariation {
  Vec2 k = Vec2::Zero();
  bool oscillates = false;
};

template <class T>
struct PolarResult {
  T value{};
  Scalar error_estimate = 0;  ///< absolute (max norm for a vector)
  Scalar scale = 0;           ///< the integral of |integrand| over the region
};

/// Initial panels of [a, b] for a field varying at `rate` (per unit of the variable) along it:
/// one per two radians of an oscillation, or graded w, w, 2w, 4w ... (w = 1 / |rate|) from the
/// end where a layer exp(rate t) is largest.
void add_line_panels(Scalar a, Scalar b, Scalar rate, bool oscillates, std::vector<Scalar>& breaks);

/// An angular sector of the unit disc about x: the pieces its rays cross, in order, as lines
/// (x + r e - A) . n = 0 written as r = -d / (e . n), and whether a ray leaves x into the fluid.
struct Sector {
  Scalar a = 0, b = 0;
  std::vector<std::pair<Vec2, Scalar>> crossed;  ///< (n, d) per piece, in order along the ray
  bool starts_inside = true;
};

/// The sectors of the section, covering [a0, a0 + 2 pi).
std::vector<Sector> sectors_of(const Section& section);

/// The angular breaks of the sectors: their ends, and the field's initial panels inside each.
std::vector<Scalar> angular_breaks(const std::vector<Sector>& sectors, const FieldVariation& v);

/// The round-off of an integrand's data that no refinement removes (the rounding of phi_i in
/// c(phi_j, phi_i)), integrated over the region: `floor` widens the budget, `noise` (its
/// measured size) enters the estimate.
struct DataRoundOff {
  Scalar floor = 0;
  Scalar noise = 0;
};

/// The integral over the fluid part of the unit disc about the section's x of g(r, e), which
/// holds the Jacobian r (and the axial weight), r in (0, 1], e the unit direction. Throws
/// NumericalError, naming `what`, when the budget is not met. The estimate is the angular
/// rule's, plus 2 pi times the mean radial estimate of the rays it evaluated and the largest of
/// a radial integral that missed its target, plus the data's noise.
template <class T, class G>
PolarResult<T> integrate_over_fluid(const Section& section, const FieldVariation& v, const G& g,
                                    DataRoundOff data, const char* what) {
  const std::vector<Sector> sectors = sectors_of(section);
  const std::vector<Scalar> breaks = angular_breaks(sectors, v);
  std::vector<Scalar> radial_breaks;
  // The ray at theta: its intervals in the fluid, each integrated over r to `target` (absolute)
  // or to a relative `coarse` tolerance; returns the value and the integral of |g|. A radial
  // integral that met its target carries at most the target and its round-off floor (50 eps of
  // its integral of |g|, whose integral over theta is 50 eps of the scale); the largest error of
  // one that did not is kept, and counts 2 pi times against the budget.
  Scalar worst_radial = 0, radial_sum = 0;
  std::int64_t rays = 0;
  auto ray = [&](Scalar theta, Scalar target, Scalar coarse, int refinements) {
    const auto it = std::upper_bound(sectors.begin(), sectors.end(), theta,
                                     [](Scalar t, const Sector& s) { return t < s.b; });
    const Sector& sector = it == sectors.end() ? sectors.back() : *it;
    const Vec2 e(std::cos(theta), std::sin(theta));
    struct Sum {
      T value;
      Scalar l1;
    } sum{zero_like<T>(), 0.0};
    auto add = [&](Scalar from, Scalar to) {
      radial_breaks.clear();
      add_line_panels(from, to, v.k.dot(e), v.oscillates, radial_breaks);
      const auto q = integrate_adaptive_panels([&](Scalar r) -> T { return g(r, e); },
                                               radial_breaks, coarse, target, refinements);
      if (!q.converged) worst_radial = std::max(worst_radial, q.error_estimate);
      radial_sum += q.error_estimate;
      sum.value += q.value;
      sum.l1 += q.l1;
    };
    Scalar from = 0;
    bool inside = sector.starts_inside;
    for (const auto& [n, d] : sector.crossed) {
      const Scalar r = std::clamp(-d / e.dot(n), from, 1.0);
      if (inside && r > from) add(from, r);
      from = r;
      inside = !inside;
    }
    if (inside && 1.0 > from) add(from, 1.0);
    ++rays;
    return sum;
  };
  // 1. The scale: the integral of |g| over the region, to a few digits.
  const auto scale_pass = integrate_adaptive_panels(
      [&](Scalar theta) { return ray(theta, 0.0, 1e-3, 50).l1; }, breaks, 1e-2, 0.0, 200);
  const Scalar scale = scale_pass.value;
  // 2. The value to the whole budget; each ray's intervals to a share of it per radian.
  const Scalar budget = kReferenceTolerance * scale + data.floor;
  const Scalar radial_target = 0.05 * budget / (2.0 * kPi);
  worst_radial = radial_sum = 0;
  rays = 0;
  // The angular rule gets what the radial targets and their round-off leave of the budget.
  const Scalar angular_target = 0.8 * budget;
  const auto q = integrate_adaptive_panels(
      [&](Scalar theta) { return ray(theta, radial_target, 0.0, 400).value; }, breaks, 0.0,
      angular_target, 4000);
  // What the radial integrals may add to the budget: their targets, their round-off floors
  // (50 eps of the scale in all), and 2 pi times any that missed.
  const Scalar reserved = 2.0 * kPi * (radial_target + worst_radial) + 50.0 * kEpsilon * scale;
  if (!q.converged || !(q.error_estimate + reserved <= budget))
    throw NumericalError(std::string(what) + " reference did not reach its tolerance (" +
                         "estimated error " + sci(q.error_estimate + reserved) +
                         " against a budget of " + sci(budget) + ")");
  const Scalar mean_radial = rays > 0 ? radial_sum / static_cast<Scalar>(rays) : 0.0;
  return {q.value, q.error_estimate + 2.0 * kPi * (mean_radial + worst_radial) + data.noise, scale};
}

/// A piece of the section seen from x: its line at distance delta, its chord half length L
/// and the range of sigma = u / L along it from the foot of x (u the coordinate along the
/// tangent).
struct PieceFromProbe {
  Vec2 foot = Vec2::Zero();  ///< the foot of x on the piece's line
  Vec2 tangent = Vec2::UnitY(), normal = Vec2::UnitX();
  Scalar delta = 0, L = 0;
  Scalar sigma_lo = 0, sigma_hi = 0;
};
std::vector<PieceFromProbe> pieces_from_probe(const Section& section);

/// The integral along the section's pieces of f(piece, sigma, rho, gap) L d sigma, where
/// rho = |y - x| and gap = 1 - rho (free of cancellation); f returns the integrand at sigma
/// without the Jacobian L. Two passes, as over the fluid: the scale, then every piece to its
/// share of the whole budget.
template <class T, class F>
PolarResult<T> integrate_along_wall(const Section& section, const FieldVariation& v, const F& f,
                                    DataRoundOff data, const char* what) {
  const std::vector<PieceFromProbe> pieces = pieces_from_probe(section);
  std::vector<std::vector<Scalar>> breaks(pieces.size());
  Scalar total_length = 0;
  for (std::size_t p = 0; p < pieces.size(); ++p) {
    const PieceFromProbe& piece = pieces[p];
    // W(|y - x|) has a kink at the foot when x lies on the piece's line.
    add_line_panels(piece.sigma_lo, piece.sigma_hi, v.k.dot(piece.tangent) * piece.L, v.oscillates,
                    breaks[p]);
    if (piece.sigma_lo < 0.0 && piece.sigma_hi > 0.0)
      breaks[p].insert(std::upper_bound(breaks[p].begin(), breaks[p].end(), 0.0), 0.0);
    total_length += piece.sigma_hi - piece.sigma_lo;
  }
  auto integrand = [&](const PieceFromProbe& piece) {
    return [&piece, &f](Scalar sigma) -> T {
      const Scalar L2 = (1.0 - piece.delta) * (1.0 + piece.delta);
      const Scalar rho = std::sqrt(piece.delta * piece.delta + L2 * sigma * sigma);
      const Scalar gap = L2 * (1.0 - sigma) * (1.0 + sigma) / (1.0 + rho);
      return f(piece, sigma, rho, gap) * piece.L;
    };
  };
  Scalar scale = 0;
  for (std::size_t p = 0; p < pieces.size(); ++p)
    scale += integrate_adaptive_panels(integrand(pieces[p]), breaks[p], 1e-3, 0.0, 50).l1;
  const Scalar budget = kReferenceTolerance * scale + data.floor;
  PolarResult<T> out{zero_like<T>(), 0.0, scale};
  CompensatedSum<T> sum;
  for (std::size_t p = 0; p < pieces.size(); ++p) {
    const Scalar share = (pieces[p].sigma_hi - pieces[p].sigma_lo) / total_length;
    const auto q =
        integrate_adaptive_panels(integrand(pieces[p]), breaks[p], 0.0, share * budget, 2000);
    sum.add(q.value);
    out.error_estimate += q.error_estimate;
  }
  if (!(out.error_estimate <= budget))
    throw NumericalError(std::string(what) + " reference did not reach its tolerance (" +
                         "estimated error " + sci(out.error_estimate) + " against a budget of " +
                         sci(budget) + ")");
  out.value = sum.value();
  out.error_estimate += data.noise;
  return out;
}

}  // namespace sphbim::detail
