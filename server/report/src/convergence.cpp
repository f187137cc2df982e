#include "report/convergence.hpp"

#include <algorithm>
#include <cmath>

#include "sphbim/convergence.hpp"
#include "sphbim/table1.hpp"
#include "sphbim/types.hpp"

namespace sphbim::report {

double OrderFit::predict(double x) const {
  return std::pow(10.0, log10_C - order * std::log10(x));
}

OrderFit fit_order(const std::vector<double>& x, const std::vector<double>& E, double min_x) {
  std::vector<double> xs, es;
  const auto collect = [&](double from) {
    xs.clear();
    es.clear();
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (x[i] >= from && E[i] > 0 && std::isfinite(E[i]) && x[i] > 0) {
        xs.push_back(x[i]);
        es.push_back(E[i]);
      }
    }
  };
  collect(min_x);
  if (xs.size() < 3) collect(0.0);
  OrderFit fit;
  fit.used = xs.size();
  if (xs.size() < 2) return fit;
  const ObservedOrders orders = observed_orders(xs, es);
  if (!std::isfinite(orders.fitted)) return fit;  // every x equal
  fit.ok = true;
  fit.order = orders.fitted;
  fit.log10_C = orders.log_C / std::log(10.0);
  fit.min_x = *std::min_element(xs.begin(), xs.end());
  fit.max_x = *std::max_element(xs.begin(), xs.end());
  return fit;
}

std::vector<Table1Match> table1_matches(const Scene& base, const std::vector<double>& R_over_dx) {
  std::vector<Table1Match> matches;
  for (const double rdx : R_over_dx) {
    Table1Match m;
    m.R_over_dx = rdx;
    try {
      m.R_over_dl = solve_table1(base, {rdx}).front().R_over_dl;
    } catch (const NumericalError& e) {
      m.failure = e.what();
    } catch (const InvalidScene& e) {
      m.failure = e.what();
    }
    matches.push_back(std::move(m));
  }
  return matches;
}

}  // namespace sphbim::report
