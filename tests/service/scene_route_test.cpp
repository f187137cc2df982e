// GET /v1/sweeps/{id}/points/{index}/scene.svg against the real server: the picture of a point's
// stored scene is the one report::scene_svg draws of sphbim::discretize for that scene, probe and
// realization, its particle count is the engine's in the point's results, and every bad id,
// index, probe, realization or query parameter is a problem document naming it.

#include <gtest/gtest.h>

#include "../common/svg_counts.hpp"
#include "io/scene_json.hpp"
#include "report/scene_svg.hpp"
#include "server_harness.hpp"
#include "sphbim/discretization.hpp"

namespace sphbim::service::testing {
namespace {

using test_support::SceneCounts;

class SceneRoute : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    harness_ = new ServerHarness("scene.db");
    harness_->start();
    // Fig. 1's discretization and a finer one, with the disorder of Fig. 1, three probes.
    sweep_ = harness_->submit(Json::parse(R"({
      "base": {"particles": {"disorder": {"sigma": 0.05}}, "faces": {"R_over_dl": 1.5},
               "probes": {"d_over_R": [0, 0.5, 1]}},
      "axes": [{"key": "particles.R_over_dx", "list": [3, 5]}]})"));
    ASSERT_TRUE(eventually([] { return harness_->terminal(sweep_); }));
  }
  static void TearDownTestSuite() {
    delete harness_;
    harness_ = nullptr;
  }
  static std::string url(const std::string& tail) {
    return "/v1/sweeps/" + std::to_string(sweep_) + tail;
  }
  /// The answer to GET `path`.
  static httplib::Result get(const std::string& path) {
    return harness_->client().Get(path.c_str());
  }
  /// The problem document of a refused GET, with its status checked.
  static Json problem(const std::string& path, int status) {
    const auto res = get(path);
    EXPECT_TRUE(res) << path;
    if (!res) return Json();
    EXPECT_EQ(res->status, status) << path << ": " << res->body;
    EXPECT_EQ(res->get_header_value("Content-Type"), "application/problem+json") << path;
    return Json::parse(res->body);
  }
  static ServerHarness* harness_;
  static std::int64_t sweep_;
};
ServerHarness* SceneRoute::harness_ = nullptr;
std::int64_t SceneRoute::sweep_ = 0;

TEST_F(SceneRoute, IsTheEnginesDiscretizationOfThePointsScene) {
  const Json points = harness_->points(sweep_);
  ASSERT_EQ(points.size(), 2u);
  const Json results = harness_->results(sweep_);
  for (const Json& point : points) {
    const std::int64_t index = point.at("index");
    // The scene the point was computed from, as the store holds it (read back from a result).
    Scene scene = report::fig1_scene();
    scene.particles.R_over_dx = point.at("parameters").at("particles.R_over_dx");
    scene.probes = NormalProbes{{0, 0.5, 1}};
    for (std::size_t probe = 0; probe < 3; ++probe) {
      const auto res = get(
          url("/points/" + std::to_string(index) + "/scene.svg?probe=" + std::to_string(probe)));
      ASSERT_TRUE(res);
      ASSERT_EQ(res->status, 200) << res->body;
      EXPECT_EQ(res->get_header_value("Content-Type"), "image/svg+xml");
      EXPECT_EQ(res->get_header_value("X-Content-Type-Options"), "nosniff");
      EXPECT_EQ(res->body, report::scene_svg(scene, discretize(scene, probe, 0)));
      // One realization: the particles drawn are those of the point's result row.
      std::int64_t particles = -1;
      for (const Json& row : results.at("items")) {
        if (row.at("index") == index &&
            std::abs(row.at("d_over_R").get<double>() - 0.5 * static_cast<double>(probe)) < 1e-12)
          particles = row.at("particles");
      }
      EXPECT_EQ(static_cast<std::int64_t>(SceneCounts::of(res->body).particles), particles)
          << "point " << index << ", probe " << probe;
    }
  }
}

TEST_F(SceneRoute, BadIdIndexProbeRealizationOrParameterIsAProblem) {
  EXPECT_EQ(problem("/v1/sweeps/999999/points/0/scene.svg", 404).at("status"), 404);
  EXPECT_NE(problem(url("/points/2/scene.svg"), 404)
                .at("detail")
                .get<std::string>()
                .find("has no point 2"),
            std::string::npos);
  EXPECT_EQ(problem(url("/points/0/scene.svg?probe=3"), 400).at("field"), "probe");
  EXPECT_EQ(problem(url("/points/0/scene.svg?probe=-1"), 400).at("field"), "probe");
  EXPECT_EQ(problem(url("/points/0/scene.svg?probe=one"), 400).at("field"), "probe");
  EXPECT_EQ(problem(url("/points/0/scene.svg?probe=0&probe=1"), 400).at("field"), "probe");
  EXPECT_EQ(problem(url("/points/0/scene.svg?realization=1"), 400).at("field"), "realization");
  EXPECT_EQ(problem(url("/points/0/scene.svg?probes=1"), 400).at("field"), "probes");
  // The path itself: only digits are an index.
  EXPECT_EQ(problem(url("/points/x/scene.svg"), 404).at("type"), "urn:sphbim:problem:no-route");
}

TEST_F(SceneRoute, AScenePicturesCannotShowIsA422NamingItsKey) {
  // A 3D point, and one with more particles in the support than a picture draws.
  const std::int64_t three_d = harness_->submit(Json::parse(R"({
    "base": {"dimension": 3}, "axes": [{"key": "faces.R_over_dl", "list": [2]}]})"));
  const std::int64_t fine = harness_->submit(Json::parse(R"({
    "axes": [{"key": "particles.R_over_dx", "list": [400]}]})"));
  const auto path = [](std::int64_t id) {
    return "/v1/sweeps/" + std::to_string(id) + "/points/0/scene.svg";
  };
  EXPECT_EQ(problem(path(three_d), 422).at("field"), "dimension");
  const Json refused = problem(path(fine), 422);
  EXPECT_EQ(refused.at("field"), "particles.R_over_dx");
  EXPECT_NE(refused.at("detail").get<std::string>().find("200000"), std::string::npos);
}

}  // namespace
}  // namespace sphbim::service::testing
