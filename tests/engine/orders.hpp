#pragma once
// Observed orders of convergence, shared by the 2D and 3D convergence tests.

#include <cmath>
#include <vector>

namespace sphbim::test {

/// Least-squares slope of log e against log n, and the local slopes of successive pairs.
struct Orders {
  double fitted = 0;
  std::vector<double> local;
};

inline Orders observed_orders(const std::vector<double>& n, const std::vector<double>& e) {
  Orders o;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double m = static_cast<double>(n.size());
  for (std::size_t i = 0; i < n.size(); ++i) {
    const double x = std::log(n[i]), y = std::log(e[i]);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
    if (i > 0) o.local.push_back(-std::log(e[i] / e[i - 1]) / std::log(n[i] / n[i - 1]));
  }
  o.fitted = -(m * sxy - sx * sy) / (m * sxx - sx * sx);
  return o;
}

}  // namespace sphbim::test
