// `sphbim report SWEEP.(json|csv|db) [--target E] [--json] [--html FILE]`: the report of a
// sweep's results. Without --json, a summary on standard output; with --json, the report
// document; with --html, also a static self-contained page. Bad input throws io::InputError,
// which run_guarded maps to exit status 2.

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

#include "cli/cli_support.hpp"
#include "cli/commands.hpp"
#include "report/html.hpp"
#include "report/report.hpp"
#include "report/sweep_source.hpp"
#include "report/web_assets.hpp"

namespace sphbim::cli {
namespace {

struct ReportCommandOptions {
  std::string sweep_path;
  std::optional<double> target;
  std::optional<std::int64_t> sweep_id;
  std::optional<std::int64_t> fig2_point;
  bool json = false;
  std::string html_path;
  std::string web_root = report::default_web_root().string();
};

int run_report(const ReportCommandOptions& o) {
  using Clock = std::chrono::steady_clock;
  // 1. Read the sweep (a missing sweep in a database is bad input too).
  const auto start = Clock::now();
  report::SweepRows sweep;
  try {
    sweep = report::load_sweep(o.sweep_path, o.sweep_id);
  } catch (const report::SweepNotFound& e) {
    throw io::InputError("--sweep", e.what());
  }
  const auto loaded = Clock::now();
  // 2. Build the report; read the page's files first, so a missing one fails before output.
  if (!o.html_path.empty()) report::read_web_file(o.web_root, "figures.js");
  const io::Json report = report::build_report(sweep, {o.target, o.fig2_point});
  const auto built = Clock::now();
  // 3. Write what was asked.
  std::cout << (o.json ? report.dump() + "\n" : report::report_summary(report)) << std::flush;
  if (!o.html_path.empty()) {
    AtomicFile page(o.html_path, "--html");
    page.out() << report::render_static_html(report, o.web_root);
    page.commit();
  }
  const auto ms = [](auto a, auto b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
  };
  std::fprintf(stderr,
               "sphbim: report: %zu points, %zu rows: read in %.0f ms, reported in %.0f ms%s%s\n",
               sweep.points.size(), sweep.rows.size(), ms(start, loaded), ms(loaded, built),
               o.html_path.empty() ? "" : "; wrote ", o.html_path.c_str());
  return kExitOk;
}

}  // namespace

Command add_report_command(CLI::App& app) {
  auto o = std::make_shared<ReportCommandOptions>();
  CLI::App* sub = app.add_subcommand(
      "report", "What each discretization of a sweep costs, and the paper's figures");
  sub->add_option("sweep", o->sweep_path,
                  "Results of `sphbim sweep` (.json or .csv) or a service database (.db)")
      ->required();
  sub->add_option("--target", o->target,
                  "Find the cheapest point whose error is at most this (every error measure)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--sweep", o->sweep_id, "Sweep id in a .db file (default: the newest)");
  sub->add_option("--fig2-point", o->fig2_point,
                  "Point index drawn in Fig. 2 (default: nearest R/dx = 3, R/dl = 1.5)");
  sub->add_flag("--json", o->json, "Print the report JSON instead of the summary");
  sub->add_option("--html", o->html_path, "Also write a self-contained HTML page of the report");
  sub->add_option("--web-root", o->web_root,
                  "Folder with figures.js, style.css and vendor/plotly.min.js")
      ->capture_default_str();
  return {sub, [o] { return run_report(*o); }};
}

}  // namespace sphbim::cli
