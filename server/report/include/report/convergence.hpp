#pragma once
// Convergence facts of a sweep: observed orders of E_dx and E_dl at the wall (the paper's
// Fig. 3), and the Table I match R/dl* of each R/dx (the paper's Table I, Fig. 4's curve).

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "sphbim/scene.hpp"

namespace sphbim::report {

/// E ~ C h^p with h = 1 / x: the least-squares line log E = log C - p log x.
struct OrderFit {
  bool ok = false;     ///< false with fewer than 2 usable values
  double order = 0;    ///< p
  double log10_C = 0;  ///< log10 C
  std::size_t used = 0;
  double min_x = 0, max_x = 0;  ///< the range fitted
  double predict(double x) const;
};

/// Fits over the values with x >= min_x and E > 0 (the asymptotic range); when fewer than 3
/// qualify, over every value with E > 0.
OrderFit fit_order(const std::vector<double>& x, const std::vector<double>& E, double min_x);

struct Table1Match {
  double R_over_dx = 0;
  std::optional<double> R_over_dl;  ///< where |eps_dl| = |eps_dx| at the wall
  std::string failure;              ///< why there is none (no crossing bracketed)
};

/// sphbim::solve_table1 on `base` for each R/dx, one at a time so that one failure does not
/// hide the others.
std::vector<Table1Match> table1_matches(const Scene& base, const std::vector<double>& R_over_dx);

}  // namespace sphbim::report
