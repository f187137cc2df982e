#include "cli/sweep_runner.hpp"

#include <chrono>

namespace sphbim::cli {

void check_sweep_points(const io::SweepSpec& spec, const Limits& limits) {
  const std::int64_t count = io::point_count(spec);
  for (std::int64_t i = 0; i < count; ++i) io::scene_of_point(io::point_at(spec, i), limits);
}

SweepSummary run_sweep(const io::SweepSpec& spec, Evaluator& evaluator, SweepSink& sink,
                       const ProgressCallback& progress, const Limits& limits) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const auto seconds = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  SweepSummary summary;
  const std::int64_t total = io::point_count(spec);
  for (std::int64_t i = 0; i < total; ++i) {
    const io::SweepPoint point = io::point_at(spec, i);
    const Scene scene = io::scene_of_point(point, limits);
    sink.add(point, scene, evaluator.evaluate(scene));
    summary.points = i + 1;
    if (progress) progress({i + 1, total, seconds()});
  }
  summary.seconds = seconds();
  summary.counters = evaluator.counters();
  return summary;
}

SweepSummary run_sweep_points(const io::SweepSpec& spec, const std::vector<std::int64_t>& indices,
                              Evaluator& evaluator, SweepSink& sink,
                              const ProgressCallback& progress, const Limits& limits) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const auto seconds = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  SweepSummary summary;
  const auto total = static_cast<std::int64_t>(indices.size());
  for (const std::int64_t index : indices) {
    const io::SweepPoint point = io::point_at(spec, index);
    const Scene scene = io::scene_of_point(point, limits);
    sink.add(point, scene, evaluator.evaluate(scene));
    ++summary.points;
    if (progress) progress({summary.points, total, seconds()});
  }
  summary.seconds = seconds();
  summary.counters = evaluator.counters();
  return summary;
}

}  // namespace sphbim::cli
