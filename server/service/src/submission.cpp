#include "service/submission.hpp"

#include "io/scene_json.hpp"
#include "sphbim/evaluator.hpp"

namespace sphbim::service {

using store::NewPoint;
using store::NewSweep;

NewPoint canonical_point(const io::SweepPoint& point, const Limits& limits) {
  const Scene scene = io::scene_of_point(point, limits);
  std::string text = io::scene_to_json(scene).dump();
  std::string hash = io::point_hash_of_text(text);
  return {point.index, std::move(hash), point.parameters.dump(), std::move(text)};
}

std::vector<NewPoint> canonical_points(const io::SweepSpec& spec, const Limits& limits) {
  const std::int64_t count = io::point_count(spec);
  std::vector<NewPoint> points(static_cast<std::size_t>(count));
  // Texts cut from the canonical base where they can be (see io::PointTexts); a bad point
  // goes through the full parse, which names what is wrong with it.
  const auto texts = io::PointTexts::make(spec, limits);
  for (std::int64_t i = 0; i < count; ++i) {
    NewPoint& p = points[static_cast<std::size_t>(i)];
    if (texts && texts->write(i, p.scene, p.parameters)) {
      p.index = i;
      p.hash = io::point_hash_of_text(p.scene);
    } else {
      p = canonical_point(io::point_at(spec, i), limits);
    }
  }
  return points;
}

DecodedSubmission decode_submission(std::string_view body, const SubmissionLimits& limits,
                                    std::size_t sample_size) {
  // 1. Text to JSON, with size and depth checked before the recursive parser runs.
  io::Json request = io::parse_json_text(body, limits.parse);
  if (!request.is_object()) throw io::InputError("", "expected a JSON object (a sweep spec)");
  // 2. The service's own key, removed before the spec parser sees the rest.
  bool force = false;
  if (const auto it = request.find("force"); it != request.end()) {
    if (!it->is_boolean()) throw io::InputError("force", "expected true or false");
    force = it->get<bool>();
  }
  io::Json spec_json = request;
  spec_json.erase("force");
  // 3. The spec, then every point: parsed, validated, canonical, hashed.
  io::SweepLimits sweep_limits;
  sweep_limits.max_points = limits.max_points;
  const io::SweepSpec spec = io::sweep_from_json(spec_json, sweep_limits);
  const std::int64_t count = io::point_count(spec);
  DecodedSubmission decoded;
  NewSweep& sweep = decoded.sweep;
  sweep.request = request.dump();
  sweep.spec = spec_json.dump();
  sweep.engine_version = engine_version();
  sweep.force = force;
  for (const io::SweepAxis& axis : spec.axes) sweep.axis_keys.push_back(axis.key);
  sweep.points = canonical_points(spec, limits.scene);
  for (std::int64_t i = 0; i < count && decoded.sample.size() < sample_size; ++i) {
    decoded.sample.push_back({i, sweep.points[static_cast<std::size_t>(i)].hash,
                              io::point_at(spec, i).parameters});
  }
  return decoded;
}

}  // namespace sphbim::service
