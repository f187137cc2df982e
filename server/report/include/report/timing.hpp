#pragma once
// How the sweeps that feed the report time each discrete sum (`sphbim sweep` and
// sphbim-server, --time-min-seconds): repeated at least 3 times and for at least
// `min_seconds` in total, the minimum over the repetitions kept. One sum can take tens of
// nanoseconds; a single run of it measures the clock more than the sum. A sum whose runs took
// kEnoughTimingSeconds is not repeated: one run of 10 ms is timed to well under its own
// run-to-run spread, and three runs of a heavy disordered point tripled the sweep's time.

#include <algorithm>

#include "sphbim/evaluator.hpp"

namespace sphbim::report {

inline constexpr double kDefaultTimingSeconds = 2e-4;
inline constexpr double kEnoughTimingSeconds = 1e-2;
/// The help of --time-min-seconds, the same for `sphbim sweep`, sphbim-mpi and sphbim-server.
inline constexpr const char* kTimingOptionHelp =
    "Time each discrete sum over at least this long (at least 3 runs, unless its runs took "
    "10 ms), keeping the minimum, for `sphbim report` (0: once)";

inline TimingOptions sweep_timing(double min_seconds = kDefaultTimingSeconds) {
  TimingOptions t;
  t.min_repetitions = min_seconds > 0 ? 3 : 1;
  t.min_seconds = min_seconds;
  t.enough_seconds = std::max(min_seconds, kEnoughTimingSeconds);
  return t;
}

}  // namespace sphbim::report
