#pragma once
// The production computation of a point: its scene -> Evaluator::evaluate ->
// io::stored_result_to_json. Each worker gets its own Evaluator.
//
// The scene is the claim's canonical text, parsed; or, when the point's sweep spec gives that
// very text for the point's index (io::PointTexts), the scene the spec gives, without
// parsing JSON: a sweep of cheap points spent more time parsing scenes than evaluating them.

#include <chrono>
#include <functional>
#include <optional>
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

/// The spec (JSON text) of a sweep, if known (Store::spec).
using SpecSource = std::function<std::optional<std::string>(std::int64_t sweep_id)>;

/// A factory of engine computations, one Evaluator per call. `timing`: how each discrete sum
/// is timed for the cost report (timings are not part of the reproducible result). Without a
/// `spec_of`, every scene is parsed from its text.
ComputeFactory engine_compute_factory(const Limits& limits = {}, TestFaults faults = {},
                                      TimingOptions timing = {}, SpecSource spec_of = {});

}  // namespace sphbim::service
