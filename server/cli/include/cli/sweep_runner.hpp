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

/// Evaluates every point in order into `sink`, calling `progress` after each one. The points
/// are assumed checked (check_sweep_points); the evaluator's exceptions propagate.
SweepSummary run_sweep(const io::SweepSpec& spec, Evaluator& evaluator, SweepSink& sink,
                       const ProgressCallback& progress = {}, const Limits& limits = {});

/// run_sweep over the points `indices` alone (ascending), as a resumed `.db` sweep runs the
/// points its file is missing; `SweepProgress::total` is their number.
SweepSummary run_sweep_points(const io::SweepSpec& spec, const std::vector<std::int64_t>& indices,
                              Evaluator& evaluator, SweepSink& sink,
                              const ProgressCallback& progress = {}, const Limits& limits = {});

}  // namespace sphbim::cli
