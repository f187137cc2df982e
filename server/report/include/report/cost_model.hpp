#pragma once
// The cost of a discretization: a linear model of the measured time of one evaluation of the
// gradient at a probe,
//   t = a * particles + r * runs + b * faces + c,
// with `a` the time per particle interaction, `r` the fixed cost of one loop of the fluid sum
// (a run of lattice sites: some R/dx of them in 2D, so at small R/dx they cost as much as the
// particles), `b` per face interaction and `c` the fixed cost of a sum, fitted from the sweep's
// measurements, and checked on points held out of the fit. Results that do not count the runs
// (engine versions before 0.2) are fitted without that term.

#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace sphbim::report {

/// One timed evaluation at one probe (one realization): its work and its time.
struct CostSample {
  double particles = 0;
  double faces = 0;
  double seconds = 0;
  double runs = std::numeric_limits<double>::quiet_NaN();  ///< NaN when the result has none
};

struct CostModel {
  double seconds_per_particle = 0;  ///< a
  double seconds_per_run = 0;       ///< r (0 when fitted without runs)
  double seconds_per_face = 0;      ///< b
  double seconds_constant = 0;      ///< c
  bool with_runs = false;           ///< whether r was fitted
  std::size_t samples = 0;          ///< samples behind the fit
  double predict(const CostSample& s) const {
    return seconds_per_particle * s.particles + (with_runs ? seconds_per_run * s.runs : 0.0) +
           seconds_per_face * s.faces + seconds_constant;
  }
};

/// Least squares on relative residuals, min sum ((a P + r N + b F + c) / t - 1)^2, so that
/// cheap and dear evaluations count alike (the validation judges relative errors); with the
/// runs term only when every sample counts its runs. Samples with a time that is not positive
/// are left out. Throws std::invalid_argument with fewer samples left than coefficients, or
/// when the work does not vary enough to tell the coefficients apart.
CostModel fit_cost_model(const std::vector<CostSample>& samples);

/// The model fitted on some points and judged on the others. A point's time is the mean over
/// its probes; so is its prediction.
struct CostValidation {
  CostModel model;    ///< fitted on the training points only
  std::string split;  ///< how the points were split, in words
  std::size_t training_points = 0;
  std::vector<std::size_t> held_out;  ///< positions of the held-out points
  std::vector<double> measured;       ///< their measured time
  std::vector<double> predicted;      ///< their predicted time
  double max_relative_error = 0;
  double median_relative_error = 0;
};

/// `samples[i]` is a probe of point `sample_point[i]`; point p has discretization
/// (R_over_dx[p], R_over_dl[p]). Split: on each of R/dx and R/dl that takes at least 3
/// values, every third value (sorted, from the second) is held out; a held-out point has held
/// out values on every split axis, a training point on none, so neither its particle term nor
/// its face term was seen by the fit. With no such axis, every fourth point is held out.
/// Throws std::invalid_argument when there is too little to fit or nothing held out.
CostValidation validate_cost_model(const std::vector<CostSample>& samples,
                                   const std::vector<std::size_t>& sample_point,
                                   const std::vector<double>& R_over_dx,
                                   const std::vector<double>& R_over_dl);

}  // namespace sphbim::report
