#include "service/submission.hpp"

#include "io/scene_json.hpp"
#include "sphbim/evaluator.hpp"

namespace sphbim::service {

using store::NewSweep;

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
  // The service reads no file of its host on a client's behalf: a mesh comes as its vertices
  // and triangles (`sphbim mesh file PATH` writes them).
  if (spec_json.contains(io::Json::json_pointer("/base/wall/file")))
    throw io::InputError("base.wall.file",
                         "the service reads no files: send the mesh's vertices and triangles "
                         "(sphbim mesh file PATH writes them)");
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
  sweep.points = store::canonical_points(spec, limits.scene);
  for (std::int64_t i = 0; i < count && decoded.sample.size() < sample_size; ++i) {
    decoded.sample.push_back(
        {i, sweep.points[static_cast<std::size_t>(i)].hash, io::point_at(spec, i).parameters});
  }
  return decoded;
}

}  // namespace sphbim::service
