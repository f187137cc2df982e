#pragma once
// What an evaluation returns: per probe, its position, gamma, the terms, the errors and the
// cost. The result has the same shape whichever wall produced it: every probe reports its
// position, every gradient its vectors (Scene::dimension components, the z component 0 in 2D).
// The scalars are the gradient's component along Gradient::direction (e_x, the plane's normal
// into the fluid, by default, as the paper does), or the divergence. An optional is empty
// exactly when the scene's outputs did not need what it holds (OutputSet).

#include <cstdint>
#include <optional>
#include <vector>

#include "sphbim/types.hpp"

namespace sphbim {

/// Statistics of one error over the realizations of the particle disorder.
struct ErrorStats {
  Scalar mean = 0, std = 0, rms = 0, min = 0, max = 0;
  Scalar standard_error = 0;  ///< std / sqrt(count): the uncertainty of `mean`
  int count = 0;
  /// Relative errors whose denominator vanished (undefined) are left out of the statistics
  /// and counted here.
  int undefined = 0;
};

/// An error the outputs asked for: a single value for one realization, statistics for several.
/// A relative error whose reference is zero has no value (`value` empty) rather than a NaN, and
/// neither has statistics when every realization is undefined.
struct ErrorValue {
  std::optional<Scalar> value;      ///< set when exactly one realization was evaluated
  std::optional<ErrorStats> stats;  ///< set when several were
};

/// A term of the quantity: the continuous reference and its discretisation (the mean over
/// realizations with disorder).
struct Term {
  std::optional<Scalar> exact;
  std::optional<Scalar> discrete;
  /// Estimated absolute error of `exact` (from the quadrature, 0 for a closed form); set with it.
  std::optional<Scalar> exact_error_estimate;
};

/// A term of a gradient as a vector.
struct VectorTerm {
  std::optional<Vec3> exact;
  std::optional<Vec3> discrete;
};

/// The vectors behind the reported component of a gradient.
struct GradientVectors {
  VectorTerm fluid, boundary;
  Vec3 exact_gradient = Vec3::Zero();
};

struct Cost {
  std::int64_t particles = 0;  ///< particles inside the support (mean over realizations)
  std::int64_t faces = 0;      ///< face quadrature points inside the support
  /// Loops of the fluid sum (mean over realizations): each contiguous run of lattice sites, or
  /// block of a disordered cloud, is one SIMD loop with a fixed cost of its own (the report's
  /// cost model has a term for it).
  std::int64_t runs = 0;
  /// Measured time of the discrete fluid sum of this probe (all realizations; a disordered
  /// realization shared by several probes is split evenly), minimum over repetitions.
  Scalar fluid_seconds = 0;
  Scalar boundary_seconds = 0;  ///< measured time of the discrete boundary sum, likewise
  int timing_repetitions = 1;   ///< repetitions behind the fluid time (TimingOptions)
  int realizations = 1;         ///< realizations actually evaluated
  bool fluid_reused = false;    ///< the fluid term came from the evaluator's cache
  bool boundary_reused = false;
};

struct ProbeResult {
  /// Distance from the probe to the wall over R (for a probe on the plane's normal line, the
  /// d/R it was given).
  Scalar d_over_R = 0;
  /// The probe in the scene frame: (d, 0, 0) for a probe on the plane's normal line.
  Vec3 position = Vec3::Zero();
  Scalar gamma = 0;
  Term fluid;                 ///< <grad phi>^Omega . n  and its particle sum
  Term boundary;              ///< <grad phi>^dOmega . n and its face sum
  Scalar exact_gradient = 0;  ///< grad phi . n at the probe
  /// Every gradient's terms as vectors; empty for a divergence.
  std::optional<GradientVectors> vectors;
  std::optional<ErrorValue> E_dx;      ///< |eps_dx . n / <grad phi>^Omega . n|     (eq. 11)
  std::optional<ErrorValue> E_dl;      ///< |eps_dl . n / <grad phi>^dOmega . n|    (eq. 12)
  std::optional<ErrorValue> E_discr;   ///< (<grad phi> - <grad phi>^{dx,dl}) . n   (eq. 13)
  std::optional<ErrorValue> E_smooth;  ///< (grad phi - <grad phi>) . n, signed       (eq. 4)
  Cost cost;
};

struct SceneResult {
  std::vector<ProbeResult> probes;
};

}  // namespace sphbim
