#pragma once
// Observed orders of convergence: the stability catalogue's order cases and the engine tests'
// convergence studies fit them the same way.

#include <string>
#include <vector>

namespace sphbim::verification {

struct Orders {
  double fitted = 0;          ///< least-squares order over every refinement
  std::vector<double> local;  ///< the order between each refinement and the next
};

/// The order p of e ~ n^-p over refinements n (R/dx or R/dl, increasing): the least-squares
/// slope of log|e| against -log n, and the slopes of successive pairs. NaN where an error is 0
/// or NaN.
Orders observed_orders(const std::vector<double>& n, const std::vector<double>& e);

/// "fitted 2.003 (local 1.998 2.007)".
std::string to_string(const Orders& orders);

}  // namespace sphbim::verification
