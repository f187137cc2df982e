#pragma once
// The paper's Table I: for a given R/dx, the R/dl at which the face quadrature error equals
// the particle quadrature error in magnitude, |eps_dl . n| = |eps_dx . n| at the wall probe.

#include <vector>

#include "sphbim/scene.hpp"

namespace sphbim {

struct Table1Row {
  Scalar R_over_dx = 0;
  Scalar R_over_dl = 0;   ///< the matching face resolution
  Scalar dl_over_dx = 0;  ///< R_over_dx / R_over_dl
  Scalar eps_dx = 0;      ///< |eps_dx . n| at that R/dx (absolute)
  int disorder_realizations = 1;
};

struct Table1Options {
  /// Search interval for R/dl; the first sign change of |eps_dl| - |eps_dx| scanning upward
  /// from `R_over_dl_min` is refined by bisection (|eps_dl| is not monotone in R/dl).
  Scalar R_over_dl_min = 1.0;
  Scalar R_over_dl_max = 64.0;
  Scalar scan_step = 0.01;
  Scalar tolerance = 1e-10;
};

/// Paper's values of Table I, for comparison: R/dx -> R/dl.
struct PaperTable1Entry {
  Scalar R_over_dx, R_over_dl, dl_over_dx;
};
const std::vector<PaperTable1Entry>& paper_table1();

/// Solves Table I for `base` (its dimension, kernel, field, lattice placement and disorder; the
/// probe is the wall, d/R = 0, on the plane, and the base's first probe on any other wall) at
/// each R/dx. A 3D base scene gives the 3D table, for which the
/// paper has no values. Throws NumericalError when no crossing is bracketed.
std::vector<Table1Row> solve_table1(const Scene& base, const std::vector<Scalar>& R_over_dx,
                                    const Table1Options& options = {});

}  // namespace sphbim
