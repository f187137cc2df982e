#pragma once
// The report of a sweep: what each discretization costs and what it buys, and the data of the
// paper's figures. One JSON document (README, "The report"), drawn by web/figures.js on the
// page of sphbim-server and in the static HTML of `sphbim report --html`.
//
// Per point (a discretization, R/dx and R/dl):
//   cost          seconds: mean over its probes of fluid_seconds / realizations +
//                 boundary_seconds (each sum timed by the engine, minimum over repetitions);
//                 interactions: mean over its probes of particles + faces in the support
//   error         wall: |E_discr| at d/R = 0; max_probe: max over probes of |E_discr|;
//                 disorder_rms: the RMS over realizations of E_discr at the wall (disorder)

#include <cstdint>
#include <optional>
#include <string>

#include "report/sweep_rows.hpp"

namespace sphbim::report {

struct ReportOptions {
  /// Find the cheapest point whose error is at most this (every measure, both costs).
  std::optional<double> target;
  /// The point of Fig. 2 (a sweep index); by default the one nearest the paper's Fig. 1,
  /// R/dx = 3 and R/dl = 1.5, that has several probes.
  std::optional<std::int64_t> fig2_point;
  /// Observed orders are fitted over R/dx >= this and R/dl >= that (where the errors are in
  /// their asymptotic range), or over all values when fewer than 3 lie there.
  double order_min_R_over_dx = 8;
  double order_min_R_over_dl = 2;
};

/// Builds the report. Throws io::InputError for an option that does not fit the sweep (a
/// fig2_point that is not one of its points, a target that is not positive).
Json build_report(const SweepRows& sweep, const ReportOptions& options = {});

/// A few lines for a terminal: the cost model and its validation, the orders, the Table I
/// matches with the wasted faces, the cheapest points.
std::string report_summary(const Json& report);

}  // namespace sphbim::report
