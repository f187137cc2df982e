#pragma once
// Observed orders of convergence: how an error falls as a discretisation refines. The one fit
// of the project: the stability catalogue, the tests' convergence studies and the report's
// Fig. 3 all use it.

#include <vector>

#include "sphbim/types.hpp"

namespace sphbim {

/// e ~ C n^-p over refinements n (R/dx, R/dl, 1/R, ... increasing).
struct ObservedOrders {
  Scalar fitted = 0;          ///< p, the least-squares slope of log|e| against -log n
  Scalar log_C = 0;           ///< ln C of that line
  std::vector<Scalar> local;  ///< p between each refinement and the next
};

/// The fit over every (n, e); NaN where an error is 0 or NaN, or every n is the same.
ObservedOrders observed_orders(const std::vector<Scalar>& n, const std::vector<Scalar>& e);

}  // namespace sphbim
