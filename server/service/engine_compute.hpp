#pragma once
// The production computation of a point: canonical scene JSON -> io::scene_from_json ->
// Evaluator::evaluate -> io::result_to_json. Each worker gets its own Evaluator.

#include <chrono>
#include <string>
#include <vector>

#include "service/worker_pool.hpp"
#include "sphbim/evaluator.hpp"
#include "sphbim/scene.hpp"

namespace sphbim::service {

/// TEST ONLY. Faults injected into the computation, read from the environment variable
/// SPHBIM_TEST_FAULTS so that the reliability tests can drive the real binary:
///   "throw:PREFIX"  points whose hash starts with PREFIX throw
///   "nan:PREFIX"    points whose hash starts with PREFIX return a NaN in the result
///   "delay_ms:N"    every computation sleeps N ms first (a slow point, for kill -9 tests)
/// comma-separated, each repeatable. Unset in production; the server logs when it is set.
struct TestFaults {
  std::vector<std::string> throw_prefixes;
  std::vector<std::string> nan_prefixes;
  std::chrono::milliseconds delay{0};
  bool any() const { return !throw_prefixes.empty() || !nan_prefixes.empty() || delay.count() > 0; }
};

/// Parses the SPHBIM_TEST_FAULTS syntax; throws std::invalid_argument on a bad entry.
TestFaults parse_test_faults(const std::string& text);

/// A factory of engine computations, one Evaluator per call. `timing`: how each discrete sum
/// is timed for the cost report (timings are not part of the reproducible result).
ComputeFactory engine_compute_factory(const Limits& limits = {}, TestFaults faults = {},
                                      TimingOptions timing = {});

}  // namespace sphbim::service
