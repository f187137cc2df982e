// The CLI's database output served: write_sweep_database produces a file of the service
// schema, and the real server serves it, computing the points left uncomputed.

#include <sys/wait.h>

#include <cstdio>
#include <fstream>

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

struct ProcessRun {
  int status = -1;
  std::string output;  ///< standard output and error
};

ProcessRun run(const std::string& command) {
  ProcessRun r;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return r;
  char buffer[4096];
  while (const std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe))
    r.output.append(buffer, n);
  const int status = ::pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

TEST(SweepDatabase, OneProcessAtATimeOnADatabaseFile) {
  ServerHarness h("held.db");
  h.start();
  const std::int64_t id = h.submit(grid_spec(2));
  ASSERT_TRUE(eventually([&] { return h.terminal(id); }));
  // A second server on the same file refuses to start, and says why.
  const ProcessRun second =
      run(std::string(SPHBIM_SERVER_BINARY) + " --port 0 --db '" + h.db() + "'");
  EXPECT_EQ(second.status, 2) << second.output;
  EXPECT_NE(second.output.find("--db"), std::string::npos) << second.output;
  EXPECT_NE(second.output.find("in use by another process"), std::string::npos) << second.output;
  // So does the CLI writing a sweep into it; the file keeps its one sweep.
  const std::string spec = h.dir().file("spec.json");
  std::ofstream(spec) << grid_spec(2).dump();
  const std::string sweep =
      std::string(SPHBIM_CLI_BINARY) + " sweep '" + spec + "' --out '" + h.db() + "'";
  const ProcessRun refused = run(sweep);
  EXPECT_EQ(refused.status, 2) << refused.output;
  EXPECT_NE(refused.output.find("--out"), std::string::npos) << refused.output;
  EXPECT_NE(refused.output.find("in use by another process"), std::string::npos) << refused.output;
  EXPECT_EQ(h.get("/v1/sweeps").at("items").size(), 1u);
  // The hold ends with the server: then the CLI adds its sweep.
  ASSERT_EQ(h.process().stop(SIGTERM, std::chrono::seconds(10)), 0);
  const ProcessRun after = run(sweep);
  EXPECT_EQ(after.status, 0) << after.output;
}

}  // namespace
}  // namespace sphbim::service::testing
