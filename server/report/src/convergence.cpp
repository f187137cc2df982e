#include "report/convergence.hpp"

#include <cmath>

#include "sphbim/table1.hpp"
#include "sphbim/types.hpp"

namespace sphbim::report {
namespace {

/// Slope and intercept of the least-squares line through (u, v).
std::pair<double, double> line_fit(const std::vector<double>& u, const std::vector<double>& v) {
  const double n = static_cast<double>(u.size());
  double su = 0, sv = 0;
  for (std::size_t i = 0; i < u.size(); ++i) su += u[i], sv += v[i];
  const double mu = su / n, mv = sv / n;
  double suu = 0, suv = 0;  // centred sums: no cancellation for large logs
  for (std::size_t i = 0; i < u.size(); ++i) {
    suu += (u[i] - mu) * (u[i] - mu);
    suv += (u[i] - mu) * (v[i] - mv);
  }
  const double slope = suv / suu;
  return {slope, mv - slope * mu};
}

}  // namespace

double OrderFit::predict(double x) const {
  return std::pow(10.0, log10_C - order * std::log10(x));
}

OrderFit fit_order(const std::vector<double>& x, const std::vector<double>& E, double min_x) {
  std::vector<double> u, v;
  const auto collect = [&](double from) {
    u.clear();
    v.clear();
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (x[i] >= from && E[i] > 0 && std::isfinite(E[i]) && x[i] > 0) {
        u.push_back(std::log10(x[i]));
        v.push_back(std::log10(E[i]));
      }
    }
  };
  collect(min_x);
  if (u.size() < 3) collect(0.0);
  OrderFit fit;
  fit.used = u.size();
  if (u.size() < 2) return fit;
  const auto [slope, intercept] = line_fit(u, v);
  if (!std::isfinite(slope)) return fit;  // every x equal
  fit.ok = true;
  fit.order = -slope;
  fit.log10_C = intercept;
  fit.min_x = std::pow(10.0, *std::min_element(u.begin(), u.end()));
  fit.max_x = std::pow(10.0, *std::max_element(u.begin(), u.end()));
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
