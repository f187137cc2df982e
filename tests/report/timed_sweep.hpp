#pragma once
// A sweep run in-process the way `sphbim sweep --out FILE.json` runs it (one Evaluator, points
// in order, io::result_to_json), with the report's timing: each discrete sum repeated for
// at least `min_seconds`, the minimum kept. Until the CLI and the service take TimingOptions,
// the report tests and `timed_sweep` make their real sweeps with this.

#include "io/scene_json.hpp"
#include "io/sweep_spec.hpp"
#include "report/timing.hpp"
#include "sphbim/evaluator.hpp"

namespace sphbim::test {

inline TimingOptions report_timing(double min_seconds = report::kDefaultTimingSeconds) {
  return report::sweep_timing(min_seconds);
}

/// The results document {"spec", "engine_version", "points": [{"index", "parameters",
/// "hash", "result"}]} of `spec_json`.
inline io::Json timed_sweep(const io::Json& spec_json, const TimingOptions& timing) {
  const io::SweepSpec spec = io::sweep_from_json(spec_json);
  EvaluatorOptions options;
  options.timing = timing;
  Evaluator evaluator(options);
  io::Json points = io::Json::array();
  const std::int64_t count = io::point_count(spec);
  for (std::int64_t i = 0; i < count; ++i) {
    const io::SweepPoint point = io::point_at(spec, i);
    const Scene scene = io::scene_of_point(point);
    points.push_back({{"index", i},
                      {"parameters", point.parameters},
                      {"hash", io::point_hash(scene)},
                      {"result", io::result_to_json(scene, evaluator.evaluate(scene))}});
  }
  return {{"spec", spec_json}, {"engine_version", engine_version()}, {"points", points}};
}

}  // namespace sphbim::test
