// sphbim sweep SPEC.json --out FILE.csv|FILE.json: a parameter sweep, in-process.

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>

#include "cli/commands.hpp"
#include "cli/sweep_writers.hpp"
#include "report/timing.hpp"

namespace sphbim::cli {
namespace {

struct SweepOptions {
  std::string spec_path;
  std::string out_path;
  bool progress = false;
  std::int64_t max_points = io::SweepLimits{}.max_points;
  double time_min_seconds = report::kDefaultTimingSeconds;
  Limits limits;
  int threads = 1;
};

/// A one-line bar on stderr, redrawn at most ten times a second and at the end.
class ProgressBar {
 public:
  void operator()(const SweepProgress& p) {
    const auto now = std::chrono::steady_clock::now();
    if (p.done != p.total && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    constexpr int width = 30;
    const double fraction =
        p.total > 0 ? static_cast<double>(p.done) / static_cast<double>(p.total) : 1.0;
    const int filled = static_cast<int>(fraction * width);
    const double eta =
        p.done > 0 ? p.seconds * static_cast<double>(p.total - p.done) / static_cast<double>(p.done)
                   : 0.0;
    std::fprintf(stderr, "\r[%-*s] %lld/%lld  %.1f s  ETA %.1f s ", width,
                 std::string(static_cast<std::size_t>(filled), '#').c_str(),
                 static_cast<long long>(p.done), static_cast<long long>(p.total), p.seconds, eta);
    if (p.done == p.total) std::fputc('\n', stderr);
    std::fflush(stderr);
  }

 private:
  std::chrono::steady_clock::time_point last_{};
};

void print_summary(const SweepSummary& s, const std::string& out_path) {
  const double rate = s.seconds > 0 ? static_cast<double>(s.points) / s.seconds : 0.0;
  std::fprintf(stderr,
               "sphbim: sweep: %lld points in %.3f s (%.1f points/s); discrete terms computed: "
               "%lld fluid, %lld boundary; wrote %s\n",
               static_cast<long long>(s.points), s.seconds, rate,
               static_cast<long long>(s.counters.fluid_discrete),
               static_cast<long long>(s.counters.boundary_discrete), out_path.c_str());
}

void print_resume(const std::vector<std::int64_t>& remaining, std::int64_t total,
                  const std::string& out_path) {
  if (static_cast<std::int64_t>(remaining.size()) == total) return;
  std::fprintf(
      stderr, "sphbim: sweep: %s holds %lld of %lld points already; computing the %lld left\n",
      out_path.c_str(), static_cast<long long>(total - static_cast<std::int64_t>(remaining.size())),
      static_cast<long long>(total), static_cast<long long>(remaining.size()));
}

int run_sweep_command(const SweepOptions& options) {
  // 1. Parse the spec and check every point: bad input is refused before any work.
  const io::Json spec_json = io::parse_json_text(read_input(options.spec_path));
  const io::SweepSpec spec = io::sweep_from_json(spec_json, {options.max_points});
  check_sweep_points(spec, options.limits);
  // 2. Open the output (its temporary file) before computing, so a bad --out fails early.
  auto writer = make_sweep_writer(options.out_path, {spec_json, spec});
  // An interrupted .db sweep of this spec computes only the points its file is missing.
  const auto remaining = writer->remaining();
  if (remaining) print_resume(*remaining, io::point_count(spec), options.out_path);
  // 3. Evaluate the points with one evaluator, so shared terms are computed once: the points
  //    spread over the threads, and a sweep of fewer points than threads gives each
  //    evaluation the threads left idle.
  const std::int64_t points =
      remaining ? static_cast<std::int64_t>(remaining->size()) : io::point_count(spec);
  EvaluatorOptions evaluator_options;
  evaluator_options.limits = options.limits;
  evaluator_options.timing = report::sweep_timing(options.time_min_seconds);
  evaluator_options.threads = static_cast<int>(
      std::max<std::int64_t>(1, options.threads / std::max<std::int64_t>(points, 1)));
  Evaluator evaluator(evaluator_options);
  SweepRun run;
  if (options.progress || ::isatty(STDERR_FILENO)) run.progress = ProgressBar{};
  run.limits = options.limits;
  run.threads = static_cast<int>(std::clamp<std::int64_t>(points, 1, options.threads));
  run.points = remaining ? &*remaining : nullptr;
  const SweepSummary summary = run_sweep(spec, evaluator, *writer, run);
  // 4. Move the finished file into place and report.
  writer->commit();
  print_summary(summary, options.out_path);
  return kExitOk;
}

}  // namespace

Command add_sweep_command(CLI::App& app) {
  auto options = std::make_shared<SweepOptions>();
  CLI::App* sub = app.add_subcommand(
      "sweep", "Run a parameter sweep and write CSV, JSON or the service's SQLite file");
  sub->add_option("spec", options->spec_path, "Sweep spec JSON file, or - for standard input")
      ->required();
  sub->add_option(
         "--out,-o", options->out_path,
         "Output file; its extension picks the format (" + supported_sweep_extensions() + ")")
      ->required();
  sub->add_flag("--progress", options->progress,
                "Draw the progress bar even when standard error is not a terminal");
  sub->add_option("--max-points", options->max_points, "Refuse sweeps with more points")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--time-min-seconds", options->time_min_seconds, report::kTimingOptionHelp)
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  add_limit_options(*sub, options->limits);
  add_threads_option(*sub, options->threads,
                     "Points evaluated at once, each shared term still computed once; the output "
                     "is the same bit for bit but for the timing columns");
  return {sub, [options] { return run_sweep_command(*options); }};
}

}  // namespace sphbim::cli
