#pragma once
// What an evaluation returns: per probe, gamma, the four terms, the errors and the cost.
// A gradient is reported as its component along Scene::direction (e_x, the plane's normal into
// the fluid, by default, as the paper does); a divergence is a scalar.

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

/// An error: a single value for one realization, statistics for several. A relative error
/// whose reference is zero has no value (`value` empty) rather than a NaN.
struct ErrorValue {
  std::optional<Scalar> value;      ///< set when exactly one realization was evaluated
  std::optional<ErrorStats> stats;  ///< set when several were
};

/// A term of the gradient: the continuous reference and its discretisation (the mean over
/// realizations with disorder).
struct Term {
  Scalar exact = 0;
  Scalar discrete = 0;
  bool has_exact = false;
  bool has_discrete = false;
  /// Estimated absolute error of `exact` (from the quadrature, 0 for a closed form).
  Scalar exact_error_estimate = 0;
};

struct Cost {
  std::int64_t particles = 0;  ///< particles inside the support (mean over realizations)
  std::int64_t faces = 0;      ///< face quadrature points inside the support
  /// Measured time of the discrete fluid sum of this probe (all realizations; a disordered
  /// realization shared by several probes is split evenly), minimum over repetitions.
  Scalar fluid_seconds = 0;
  Scalar boundary_seconds = 0;  ///< measured time of the discrete boundary sum, likewise
  int timing_repetitions = 1;   ///< repetitions behind the fluid time (TimingOptions)
  int realizations = 1;         ///< realizations actually evaluated
  bool fluid_reused = false;    ///< the fluid term came from the evaluator's cache
  bool boundary_reused = false;
};

/// The vectors behind the reported component of a gradient (general 2D scenes).
struct GradientVectors {
  Vec2 fluid_exact = Vec2::Zero(), fluid_discrete = Vec2::Zero();
  Vec2 boundary_exact = Vec2::Zero(), boundary_discrete = Vec2::Zero();
  Vec2 exact_gradient = Vec2::Zero();
};

struct ProbeResult {
  /// Distance from the probe to the wall over R (for a plane probe, the d/R it was given).
  Scalar d_over_R = 0;
  /// The probe in the scene frame: (d, 0) for a probe on the plane's normal line.
  Vec2 position = Vec2::Zero();
  Scalar gamma = 0;
  Term fluid;                 ///< <grad phi>^Omega . e_x  and its particle sum
  Term boundary;              ///< <grad phi>^dOmega . e_x and its face sum
  Scalar exact_gradient = 0;  ///< grad phi . e_x at the probe
  ErrorValue E_dx;            ///< |eps_dx . n / <grad phi>^Omega . n|          (eq. 11)
  ErrorValue E_dl;            ///< |eps_dl . n / <grad phi>^dOmega . n|         (eq. 12)
  ErrorValue E_discr;         ///< (<grad phi> - <grad phi>^{dx,dl}) . n, signed (eq. 13)
  ErrorValue E_smooth;        ///< (grad phi - <grad phi>) . n, signed            (eq. 4)
  Cost cost;
  /// Set for a gradient evaluated by the general 2D path (polygon walls, point probes, a
  /// direction other than e_x): the terms as vectors; the scalars above are their components.
  std::optional<GradientVectors> vectors;
};

struct SceneResult {
  std::vector<ProbeResult> probes;
};

}  // namespace sphbim
