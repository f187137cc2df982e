#include "sphbim/convergence.hpp"

#include <cmath>

namespace sphbim {

ObservedOrders observed_orders(const std::vector<Scalar>& n, const std::vector<Scalar>& e) {
  ObservedOrders o;
  const auto m = static_cast<Scalar>(n.size());
  Scalar su = 0, sv = 0;
  for (std::size_t i = 0; i < n.size(); ++i) {
    su += std::log(n[i]);
    sv += std::log(std::abs(e[i]));
    if (i > 0) o.local.push_back(-std::log(std::abs(e[i] / e[i - 1])) / std::log(n[i] / n[i - 1]));
  }
  // Centred sums: no cancellation for large logs.
  const Scalar mu = su / m, mv = sv / m;
  Scalar suu = 0, suv = 0;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const Scalar u = std::log(n[i]) - mu, v = std::log(std::abs(e[i])) - mv;
    suu += u * u;
    suv += u * v;
  }
  const Scalar slope = suv / suu;
  o.fitted = -slope;
  o.log_C = mv - slope * mu;
  return o;
}

}  // namespace sphbim
