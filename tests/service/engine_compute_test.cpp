// The production computation: a scene taken from its sweep's spec gives the result parsing
// the stored text gives, and the stored text wins whenever the two differ.

#include "service/engine_compute.hpp"

#include <gtest/gtest.h>

#include "io/scene_json.hpp"
#include "io/sweep_spec.hpp"
#include "service/submission.hpp"

namespace sphbim::service {
namespace {

using store::canonical_points;
using store::Claim;
using store::NewPoint;

const char* const kSpec = R"({
  "base": {"field": {"type": "sine", "k": [0.7, 0.2]}, "probes": {"d_over_R": [0, 0.3]}},
  "axes": [{"key": "particles.R_over_dx", "list": [2, 3.5, 6]},
           {"key": "faces.R_over_dl", "linspace": {"start": 1, "stop": 4, "count": 3}}]})";

/// The result without its timings, which differ from run to run.
Json without_timings(Json result) {
  for (Json& probe : result.at("probes")) {
    Json& cost = probe.at("cost");
    for (auto it = cost.begin(); it != cost.end();) {
      it = it.key().ends_with("_seconds") ? cost.erase(it) : std::next(it);
    }
  }
  return result;
}

std::vector<Claim> claims_of(const std::vector<NewPoint>& points) {
  std::vector<Claim> claims;
  for (const NewPoint& p : points) claims.push_back({7, p.index, p.hash, p.scene, 1, 1});
  return claims;
}

SpecSource spec_of_sweep_7(std::string spec) {
  return [spec](std::int64_t id) -> std::optional<std::string> {
    if (id != 7) return std::nullopt;
    return spec;
  };
}

TEST(EngineCompute, ASceneFromTheSpecGivesTheResultOfTheParsedText) {
  const auto spec = io::sweep_from_json(Json::parse(kSpec));
  const auto claims = claims_of(canonical_points(spec, {}));
  ASSERT_EQ(claims.size(), 9u);
  const ComputeFn from_spec = engine_compute_factory({}, {}, {}, spec_of_sweep_7(kSpec))();
  const ComputeFn parsed = engine_compute_factory()();
  for (const Claim& c : claims) {
    EXPECT_EQ(without_timings(from_spec(c)), without_timings(parsed(c))) << c.scene;
  }
}

TEST(EngineCompute, TheStoredSceneWinsOverASpecThatGivesAnotherText) {
  const auto spec = io::sweep_from_json(Json::parse(kSpec));
  auto points = canonical_points(spec, {});
  // Point 0's stored scene says R/dx = 5, which the spec does not give at index 0.
  Json changed = Json::parse(points[0].scene);
  changed["particles"]["R_over_dx"] = 5.0;
  points[0].scene = changed.dump();
  const Claim claim = claims_of(points)[0];
  const ComputeFn from_spec = engine_compute_factory({}, {}, {}, spec_of_sweep_7(kSpec))();
  const Scene stored = io::scene_from_json(changed);
  const Json expected = io::stored_result_to_json(stored, Evaluator().evaluate(stored));
  EXPECT_EQ(without_timings(from_spec(claim)), without_timings(expected));
  // ... and it is not the spec's point 0.
  const Scene spec_point = io::scene_of_point(io::point_at(spec, 0), {});
  EXPECT_NE(without_timings(from_spec(claim)), without_timings(io::stored_result_to_json(
                                                   spec_point, Evaluator().evaluate(spec_point))));
}

TEST(EngineCompute, ASpecThatCannotBeReadFallsBackToTheText) {
  const auto spec = io::sweep_from_json(Json::parse(kSpec));
  const auto claims = claims_of(canonical_points(spec, {}));
  const ComputeFn broken = engine_compute_factory({}, {}, {}, spec_of_sweep_7("{not json"))();
  const ComputeFn parsed = engine_compute_factory()();
  EXPECT_EQ(without_timings(broken(claims[4])), without_timings(parsed(claims[4])));
}

}  // namespace
}  // namespace sphbim::service
