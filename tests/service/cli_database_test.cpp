// The CLI's database output served: write_sweep_database produces a file of the service
// schema, and the real server serves it, computing the points left uncomputed.

#include "io/scene_json.hpp"
#include "server_harness.hpp"
#include "sphbim/evaluator.hpp"
#include "store/sweep_database.hpp"

namespace sphbim::service::testing {
namespace {

using store::write_sweep_database;

TEST(SweepDatabase, TheServerServesAFileWrittenInProcess) {
  ServerHarness h("cli.db");
  const Json spec = grid_spec(2, 3, 4);
  const io::SweepSpec parsed = io::sweep_from_json(spec);
  const auto points = io::expand_points(parsed);
  ASSERT_EQ(points.size(), 4u);
  std::vector<Json> results;
  for (const auto& p : points) {
    const Scene scene = io::scene_from_json(p.scene);
    results.push_back(io::result_to_json(scene, evaluate(scene)));
  }
  results[2] = nullptr;                           // not computed: the server will do it
  results[3] = Json{{"error", "out of memory"}};  // failed in the CLI
  const std::int64_t id = write_sweep_database(h.db(), spec, points, results);
  h.start();
  Json status = h.status(id);
  EXPECT_EQ(status.at("total"), 4);
  ASSERT_TRUE(eventually([&] { return h.terminal(id); }));
  status = h.status(id);
  EXPECT_EQ(status.at("counts").at("done"), 3);
  EXPECT_EQ(status.at("counts").at("failed"), 1);
  EXPECT_EQ(h.points(id, "&state=failed")[0].at("reason"), "out of memory");
  EXPECT_EQ(h.results(id).at("items").size(), 3u);
  EXPECT_EQ(status.at("axis_keys"), Json({"particles.R_over_dx", "faces.R_over_dl"}));
}

}  // namespace
}  // namespace sphbim::service::testing
