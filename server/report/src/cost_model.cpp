#include "report/cost_model.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sphbim::report {
namespace {

/// For each value, whether it is held out: every third distinct value from the second.
/// Empty when there are fewer than 3 distinct values (that axis does not split).
std::vector<bool> held_out_values(const std::vector<double>& values) {
  std::vector<double> distinct = values;
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  if (distinct.size() < 3) return {};
  std::vector<bool> held(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    const auto rank =
        std::lower_bound(distinct.begin(), distinct.end(), values[i]) - distinct.begin();
    held[i] = rank % 3 == 1;
  }
  return held;
}

enum class Role { training, held_out, unused };

std::vector<Role> split_points(const std::vector<double>& R_over_dx,
                               const std::vector<double>& R_over_dl, std::string& split) {
  const std::vector<bool> by_dx = held_out_values(R_over_dx);
  const std::vector<bool> by_dl = held_out_values(R_over_dl);
  std::vector<Role> roles(R_over_dx.size(), Role::training);
  if (by_dx.empty() && by_dl.empty()) {
    split = "every fourth point held out (neither R/dx nor R/dl takes 3 values)";
    for (std::size_t p = 0; p < roles.size(); ++p) {
      if (p % 4 == 3) roles[p] = Role::held_out;
    }
    return roles;
  }
  split = std::string("every third value of") + (by_dx.empty() ? "" : " R/dx") +
          (!by_dx.empty() && !by_dl.empty() ? " and of" : "") + (by_dl.empty() ? "" : " R/dl") +
          " held out: held-out points have neither their particle term nor their face term in "
          "the fit";
  for (std::size_t p = 0; p < roles.size(); ++p) {
    const bool dx_held = !by_dx.empty() && by_dx[p];
    const bool dl_held = !by_dl.empty() && by_dl[p];
    const bool all_held = (by_dx.empty() || dx_held) && (by_dl.empty() || dl_held);
    roles[p] = all_held ? Role::held_out : (dx_held || dl_held ? Role::unused : Role::training);
  }
  return roles;
}

double median(std::vector<double> values) {
  if (values.empty()) return 0;
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  if (values.size() % 2 == 1) return *mid;
  return 0.5 * (*mid + *std::max_element(values.begin(), mid));
}

}  // namespace

CostModel fit_cost_model(const std::vector<CostSample>& samples) {
  std::vector<const CostSample*> usable;
  for (const CostSample& s : samples) {
    if (s.seconds > 0 && std::isfinite(s.seconds)) usable.push_back(&s);
  }
  const bool with_runs =
      !usable.empty() && std::all_of(usable.begin(), usable.end(),
                                     [](const CostSample* s) { return std::isfinite(s->runs); });
  const Eigen::Index unknowns = with_runs ? 4 : 3;
  if (static_cast<Eigen::Index>(usable.size()) < unknowns) {
    throw std::invalid_argument("the cost model needs at least " + std::to_string(unknowns) +
                                " timed evaluations, found " + std::to_string(usable.size()));
  }
  // Each row of the system divided by its own time: residuals are relative. Columns: particles,
  // faces, constant, then runs.
  Eigen::MatrixXd A(static_cast<Eigen::Index>(usable.size()), unknowns);
  Eigen::VectorXd y = Eigen::VectorXd::Ones(A.rows());
  for (Eigen::Index i = 0; i < A.rows(); ++i) {
    const CostSample& s = *usable[static_cast<std::size_t>(i)];
    A(i, 0) = s.particles / s.seconds;
    A(i, 1) = s.faces / s.seconds;
    A(i, 2) = 1.0 / s.seconds;
    if (with_runs) A(i, 3) = s.runs / s.seconds;
  }
  // Columns scaled to unit norm, so that the rank test compares like with like.
  const Eigen::VectorXd scale = A.colwise().norm().transpose().cwiseMax(1e-300);
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A * scale.cwiseInverse().asDiagonal());
  if (qr.rank() < unknowns) {
    throw std::invalid_argument(
        with_runs ? "the cost model needs particles, runs and faces that vary independently "
                    "across the sweep"
                  : "the cost model needs particles and faces that vary independently across "
                    "the sweep");
  }
  const Eigen::VectorXd x = qr.solve(y).cwiseQuotient(scale);
  CostModel m;
  m.seconds_per_particle = x[0];
  m.seconds_per_face = x[1];
  m.seconds_constant = x[2];
  m.seconds_per_run = with_runs ? x[3] : 0.0;
  m.with_runs = with_runs;
  m.samples = usable.size();
  return m;
}

CostValidation validate_cost_model(const std::vector<CostSample>& samples,
                                   const std::vector<std::size_t>& sample_point,
                                   const std::vector<double>& R_over_dx,
                                   const std::vector<double>& R_over_dl) {
  CostValidation v;
  const std::vector<Role> roles = split_points(R_over_dx, R_over_dl, v.split);
  // 1. Fit on the probes of the training points.
  std::vector<CostSample> training;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (roles[sample_point[i]] == Role::training) training.push_back(samples[i]);
  }
  v.model = fit_cost_model(training);
  // 2. Each held-out point: the mean measured and predicted time of its probes.
  const std::size_t n = R_over_dx.size();
  std::vector<double> measured(n, 0), predicted(n, 0);
  std::vector<int> probes(n, 0);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const std::size_t p = sample_point[i];
    if (roles[p] != Role::held_out || !(samples[i].seconds > 0)) continue;
    measured[p] += samples[i].seconds;
    predicted[p] += v.model.predict(samples[i]);
    ++probes[p];
  }
  std::vector<double> errors;
  for (std::size_t p = 0; p < n; ++p) {
    if (roles[p] == Role::training) ++v.training_points;
    if (probes[p] == 0) continue;
    v.held_out.push_back(p);
    v.measured.push_back(measured[p] / probes[p]);
    v.predicted.push_back(predicted[p] / probes[p]);
    errors.push_back(std::abs(v.predicted.back() - v.measured.back()) / v.measured.back());
  }
  if (errors.empty()) throw std::invalid_argument("no timed point was held out");
  // 3. Max and median relative error.
  v.max_relative_error = *std::max_element(errors.begin(), errors.end());
  v.median_relative_error = median(errors);
  return v;
}

}  // namespace sphbim::report
