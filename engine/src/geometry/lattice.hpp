#pragma once
// The particle lattice in units of the support radius R, and the runs of its sites that a
// geometry hands to the sums. Every length inside the pipeline is in units of R (the support
// has radius 1): the sums, references and faces then neither overflow nor underflow whatever R
// is, and a term is its unit value divided by R.
//
// Sites lie at ((i + ox) h, (k + oy) h) in 2D and ((i + ox) h, (k + oy) h, (m + oz) h) in 3D,
// h = dx / R, in the scene frame. A run is a line of consecutive sites along the last axis (y in
// 2D, z in 3D) at fixed leading indices: the sums walk a run in SIMD lanes, with its fixed
// coordinates hoisted out of the loop.

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "pipeline/function_ref.hpp"
#include "sphbim/types.hpp"

namespace sphbim::detail {

struct Lattice {
  Scalar h = 0.25;  ///< dx / R
  Vec3 offset = Vec3(0.5, 0.0, 0.0);
  int dimension = 2;

  /// The coordinate of index n along `axis` (0, 1, 2).
  Scalar coordinate(int axis, std::int64_t n) const {
    return (static_cast<Scalar>(n) + offset[axis]) * h;
  }
  /// Indices n with |coordinate(axis, n) - c| < half, a superset: [ceil, floor] of the ends, so
  /// a site on either end is included and trimmed by the caller's strict test.
  void index_range(int axis, Scalar c, Scalar half, std::int64_t& first, std::int64_t& last) const {
    first = static_cast<std::int64_t>(std::ceil((c - half) / h - offset[axis]));
    last = static_cast<std::int64_t>(std::floor((c + half) / h - offset[axis]));
  }
  /// Sites per unit volume of the support: h^-dimension.
  Scalar volume() const { return dimension == 3 ? h * h * h : h * h; }
};

/// Sites (i, [k,] first + n) for n in [0, count): i the index along x, k along y (3D only), the
/// run along the last axis.
struct SiteRun {
  std::int64_t i = 0;
  std::int64_t k = 0;
  std::int64_t first = 0;
  std::int64_t count = 0;
};

/// Index intervals meaning "the whole line".
inline constexpr std::int64_t kWholeLineLo = INT64_MIN / 4;
inline constexpr std::int64_t kWholeLineHi = INT64_MAX / 4;

/// A ball of the region whose sites a sum or a disordered cloud needs.
struct Ball {
  Vec3 centre = Vec3::Zero();
  Scalar radius = 1;
};

/// Sorts index intervals (a flat list lo0, hi0, lo1, hi1, ...) and merges those that overlap
/// or touch.
void merge_intervals(std::vector<std::int64_t>& intervals);

/// Appends to `out` the intersection of the sorted disjoint index intervals `a` and `b` (flat
/// lists) as runs of the line (i, k).
void add_intersection(std::int64_t i, std::int64_t k, const std::vector<std::int64_t>& a,
                      const std::vector<std::int64_t>& b, std::vector<SiteRun>& out);

/// The interval of indices along the last axis of the sites strictly inside `ball` on a line
/// at squared distance `across2` from its centre, the ball's half chord on it being `half`;
/// false when none. Only the two ends can touch the sphere: they are tested exactly.
inline bool indices_in_ball(const Lattice& lattice, const Ball& ball, Scalar across2, Scalar half,
                            std::int64_t& first, std::int64_t& last) {
  const int axis = lattice.dimension - 1;
  const Scalar c = ball.centre[axis], r2 = ball.radius * ball.radius;
  lattice.index_range(axis, c, half, first, last);
  auto inside = [&](std::int64_t n) {
    const Scalar t = lattice.coordinate(axis, n) - c;
    return across2 + t * t < r2;
  };
  if (first <= last && !inside(first)) ++first;
  if (first <= last && !inside(last)) --last;
  return first <= last;
}

/// Receives the runs of a sum chunk by chunk, in order: nothing of the size of the support is
/// stored (a 3D support at R/dx = 128 has 2.6e4 lines).
using RunSink = FunctionRef<void(std::span<const SiteRun>)>;

/// Where a lattice line lies: wholly in the fluid, wholly out of it, or crossing the wall (its
/// fluid intervals must be asked for).
enum class LineSide { fluid, solid, crossing };

/// The runs of the lattice sites strictly inside the union of `balls` and strictly inside the
/// fluid, line by line in increasing (i, k). `fluid.side(X, Y)` says where the line at (X[, Y])
/// lies; for a crossing line `fluid.intervals(X, Y, lo, hi, intervals)` appends the sorted
/// disjoint index intervals of its fluid sites whose coordinate along it lies in [lo, hi] (the
/// balls' extent there). The runs go to `sink` in chunks; `out`, `wanted` and `allowed` are
/// scratch.
template <class Fluid>
void runs_in_balls(const Lattice& lattice, std::span<const Ball> balls, const Fluid& fluid,
                   RunSink sink, std::vector<SiteRun>& out, std::vector<std::int64_t>& wanted,
                   std::vector<std::int64_t>& allowed) {
  constexpr std::size_t kChunk = 512;
  out.clear();
  if (balls.empty()) return;
  const int last_axis = lattice.dimension - 1;
  const bool one_ball = balls.size() == 1;
  std::int64_t i_first = INT64_MAX, i_last = INT64_MIN;
  for (const Ball& b : balls) {
    std::int64_t a = 0, z = -1;
    lattice.index_range(0, b.centre.x(), b.radius, a, z);
    i_first = std::min(i_first, a);
    i_last = std::max(i_last, z);
  }
  // One line: the balls' index intervals on it, then the fluid's part of them. The common
  // case, one ball and a line wholly in the fluid, is one run and touches no list.
  auto line = [&](std::int64_t i, std::int64_t k, Scalar X, Scalar Y) {
    const LineSide side = fluid.side(X, Y);
    if (side == LineSide::solid) return;
    wanted.clear();
    Scalar lo = std::numeric_limits<Scalar>::infinity(), hi = -lo;
    for (const Ball& b : balls) {
      const Scalar u = X - b.centre.x();
      Scalar across2 = u * u;
      Scalar half2 = (b.radius - u) * (b.radius + u);  // exact near the sphere
      if (lattice.dimension == 3) {
        const Scalar v = Y - b.centre.y();
        across2 += v * v;
        half2 -= v * v;
      }
      if (!(half2 > 0.0)) continue;
      const Scalar half = std::sqrt(half2);
      std::int64_t first = 0, last = -1;
      if (!indices_in_ball(lattice, b, across2, half, first, last)) continue;
      if (one_ball && side == LineSide::fluid) {
        out.push_back({i, k, first, last - first + 1});
        return;
      }
      wanted.push_back(first);
      wanted.push_back(last);
      const Scalar c = b.centre[last_axis];
      // Plain comparisons: std::min's reference to the temporary reads to GCC 12 as a dangling
      // pointer once a geometry's intervals() is inlined below.
      if (c - half < lo) lo = c - half;
      if (c + half > hi) hi = c + half;
    }
    if (wanted.empty()) return;
    merge_intervals(wanted);
    allowed.clear();
    if (side == LineSide::fluid) {
      allowed.push_back(kWholeLineLo);
      allowed.push_back(kWholeLineHi);
    } else {
      fluid.intervals(X, Y, lo, hi, allowed);
    }
    add_intersection(i, k, wanted, allowed, out);
  };
  for (std::int64_t i = i_first; i <= i_last; ++i) {
    const Scalar X = lattice.coordinate(0, i);
    if (lattice.dimension == 2) {
      line(i, 0, X, 0.0);
      continue;
    }
    std::int64_t k_first = INT64_MAX, k_last = INT64_MIN;
    for (const Ball& b : balls) {
      const Scalar u = X - b.centre.x(), disk2 = (b.radius - u) * (b.radius + u);
      if (!(disk2 > 0.0)) continue;
      std::int64_t a = 0, z = -1;
      lattice.index_range(1, b.centre.y(), std::sqrt(disk2), a, z);
      k_first = std::min(k_first, a);
      k_last = std::max(k_last, z);
    }
    for (std::int64_t k = k_first; k <= k_last; ++k) line(i, k, X, lattice.coordinate(1, k));
    if (out.size() >= kChunk) {
      sink(out);
      out.clear();
    }
  }
  if (!out.empty()) sink(out);
  out.clear();
}

}  // namespace sphbim::detail
