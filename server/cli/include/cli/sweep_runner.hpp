#pragma once
// Runs a sweep in-process: every point through one Evaluator, so terms shared between points
// (the fluid term of an R/dx, the boundary term of an R/dl) are computed once. Results stream
// to a sink in point order, so memory stays flat however many points there are; the output
// formats (CSV, JSON, and later SQLite) are sinks.

#include <cstdint>
#include <functional>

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

/// Evaluates every point into `sink`, calling `progress` after each one. `threads` threads
/// evaluate points at once with the one evaluator (each shared term is still computed once,
/// by the point claimed first); the sink and `progress` still see the points in point order,
/// through a reorder buffer of at most kReorderPointsPerThread * threads points. The points are
/// assumed checked (check_sweep_points); the first failing point's exception propagates, once
/// every thread has stopped.
SweepSummary run_sweep(const io::SweepSpec& spec, Evaluator& evaluator, SweepSink& sink,
                       const ProgressCallback& progress = {}, const Limits& limits = {},
                       int threads = 1);

inline constexpr std::int64_t kReorderPointsPerThread = 4;

}  // namespace sphbim::cli
