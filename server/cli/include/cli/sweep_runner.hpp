#pragma once
// Runs a sweep in-process: every point through one Evaluator, so terms shared between points
// (the fluid term of an R/dx, the boundary term of an R/dl) are computed once. Results stream
// to a sink in point order, so memory stays flat however many points there are; the output
// formats (CSV, JSON, and later SQLite) are sinks.

#include <cstdint>
#include <functional>
#include <vector>

#include "io/sweep_spec.hpp"
#include "sphbim/evaluator.hpp"

namespace sphbim::cli {

/// Receives each evaluated point, in point order.
class SweepSink {
 public:
  virtual ~SweepSink() = default;
  virtual void add(const io::SweepPoint& point, const Scene& scene, const SceneResult& result) = 0;
};

struct SweepProgress {
  std::int64_t done = 0;
  std::int64_t total = 0;
  double seconds = 0;  ///< since the first evaluation started
};
using ProgressCallback = std::function<void(const SweepProgress&)>;

struct SweepSummary {
  std::int64_t points = 0;
  double seconds = 0;
  WorkCounters counters;  ///< the evaluator's counters when the sweep ended
};

/// Validates the scene of every point, so that bad input is refused before any work. Throws
/// io::InputError naming the first bad point.
void check_sweep_points(const io::SweepSpec& spec, const Limits& limits = {});

inline constexpr std::int64_t kReorderPointsPerThread = 4;

/// How a sweep runs: its progress callback, limits, threads, and which points.
struct SweepRun {
  ProgressCallback progress = {};
  Limits limits = {};
  /// Threads evaluating points at once with the one evaluator (each shared term is still
  /// computed once, by the point claimed first); the sink and `progress` still see the points
  /// in order, through a reorder buffer of at most kReorderPointsPerThread * threads points.
  int threads = 1;
  /// The points to run, ascending (a resumed `.db` sweep: those its file is missing), or null
  /// for every point of the spec. SweepProgress::total is their number.
  const std::vector<std::int64_t>* points = nullptr;
};

/// Evaluates the points of `run` into `sink`, in order, calling `run.progress` after each one.
/// The points are assumed checked (check_sweep_points); the first failing point's exception
/// propagates, once every thread has stopped.
SweepSummary run_sweep(const io::SweepSpec& spec, Evaluator& evaluator, SweepSink& sink,
                       const SweepRun& run = {});

}  // namespace sphbim::cli
