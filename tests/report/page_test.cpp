// The page in headless Chromium against the real sphbim-server (SPHBIM_SERVER_BINARY) computing a
// real sweep: every figure drew its data, with the expected number of traces and no error on
// the page, and the scene of Fig. 2's point shows the picture its route draws; the report
// route answers JSON and problem+json; a screenshot is saved
// (SPHBIM_SCREENSHOT_DIR/page.png) for a human to look at.
//
// Needs Debian's `chromium` (CHROMIUM_BINARY, found at configure time); without it the test
// is skipped and says so.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "service/http.hpp"
#include "service/tools/server_process.hpp"
#include "svg_counts.hpp"
#include "test_support.hpp"

namespace sphbim::report {
namespace {

using Json = nlohmann::json;
using namespace std::chrono_literals;

template <class F>
bool eventually(F condition, std::chrono::steady_clock::duration deadline = 60s) {
  const auto end = std::chrono::steady_clock::now() + deadline;
  while (std::chrono::steady_clock::now() < end) {
    if (condition()) return true;
    std::this_thread::sleep_for(20ms);
  }
  return condition();
}

/// Chromium's flags for a deterministic, offline, headless run.
std::string chromium(const std::string& user_dir, const std::string& what, const std::string& url) {
  return std::string(CHROMIUM_BINARY) +
         " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
         " --disable-background-networking --disable-component-update --disable-sync"
         " --hide-scrollbars --window-size=1200,6400 --user-data-dir=" +
         user_dir + " --virtual-time-budget=10000 " + what + " '" + url + "'";
}

std::string run_capture(const std::string& command) {
  std::string out;
  FILE* pipe = ::popen((command + " 2>/dev/null").c_str(), "r");
  char buffer[65536];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) out.append(buffer, n);
  ::pclose(pipe);
  return out;
}

/// The JSON the page wrote into <pre id="figure-status"> (or another such <pre>: text,
/// HTML-escaped in the DOM dump).
Json figure_status(const std::string& dom, const std::string& id = "figure-status") {
  const std::string open = "<pre id=\"" + id + "\"";
  const auto start = dom.find('>', dom.find(open));
  const auto end = dom.find("</pre>", start);
  if (dom.find(open) == std::string::npos || end == std::string::npos) return nullptr;
  std::string text = dom.substr(start + 1, end - start - 1);
  for (const auto& [entity, c] :
       {std::pair{"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&amp;", "&"}}) {
    for (auto at = text.find(entity); at != std::string::npos; at = text.find(entity, at + 1)) {
      text.replace(at, std::string(entity).size(), c);
    }
  }
  return Json::parse(text, nullptr, false);
}

TEST(Page, DrawsEveryFigureOfARealSweep) {
  if (std::string(CHROMIUM_BINARY).empty()) GTEST_SKIP() << "chromium is not installed";
  test::TempDir dir;
  service::tools::ServerProcessOptions o;
  o.binary = SPHBIM_SERVER_BINARY;
  o.db = (dir.path() / "page.db").string();
  o.log = (dir.path() / "server.log").string();
  o.args = {"--time-min-seconds", "2e-4"};  // the report's timing (the server's default is 0)
  service::tools::ServerProcess server(o);
  httplib::Client client("127.0.0.1", server.port());

  // 1. A real sweep: 6 x 6 points of the default scene, five probes.
  const Json spec = Json::parse(R"({"base": {"probes": {"d_over_R": [0, 0.25, 0.5, 0.75, 1]}},
    "axes": [{"key": "particles.R_over_dx", "list": [2, 3, 4, 6, 8, 12]},
             {"key": "faces.R_over_dl", "list": [1, 1.5, 2, 3, 4, 6]}]})");
  const auto posted = client.Post("/v1/sweeps", spec.dump(), "application/json");
  ASSERT_TRUE(posted);
  ASSERT_EQ(posted->status, 202) << posted->body;
  const auto id = Json::parse(posted->body)["id"].get<std::int64_t>();
  const std::string sweep = "/v1/sweeps/" + std::to_string(id);
  ASSERT_TRUE(eventually([&] {
    const auto r = client.Get(sweep.c_str());
    return r && r->status == 200 && Json::parse(r->body)["state"] == "done";
  }));

  // 2. The report route: JSON for the sweep, problem+json for the rest.
  const auto report_response = client.Get((sweep + "/report?target=0.01").c_str());
  ASSERT_TRUE(report_response);
  ASSERT_EQ(report_response->status, 200) << report_response->body;
  const Json report = Json::parse(report_response->body);
  EXPECT_EQ(report["points"]["with_results"].get<int>(), 36);
  EXPECT_EQ(client.Get("/v1/sweeps/999/report")->status, 404);
  EXPECT_EQ(client.Get((sweep + "/report?target=abc").c_str())->status, 400);
  EXPECT_EQ(client.Get((sweep + "/report?bogus=1").c_str())->status, 400);
  EXPECT_EQ(client.Get("/")->status, 200);
  EXPECT_EQ(client.Get("/web/plotly.min.js")->status, 200);
  EXPECT_EQ(client.Get("/web/../CMakeLists.txt")->status, 404);

  // 3. The page in Chromium: the DOM after the figures drew, then a screenshot.
  const std::string url =
      "http://127.0.0.1:" + std::to_string(server.port()) + "/?sweep=" + std::to_string(id);
  const std::string dom =
      run_capture(chromium((dir.path() / "chromium-dom").string(), "--dump-dom", url));
  const Json status = figure_status(dom);
  ASSERT_TRUE(status.is_object()) << "the page wrote no figure status";
  EXPECT_EQ(status["state"], "drawn") << status.dump();
  EXPECT_EQ(status["errors"], Json::array()) << status.dump();
  EXPECT_EQ(status["sweep"].get<std::int64_t>(), id);
  // Expected traces, from the report: measures present without disorder: bound, wall,
  // max_probe.
  const std::size_t measures = report["measures"].size();
  ASSERT_EQ(measures, 3u);
  const std::map<std::string, std::size_t> expected = {{"fig2", 6},
                                                       {"fig3", 4},
                                                       {"fig4", 3},
                                                       {"table1", 1},
                                                       {"error_vs_time", 2 * measures},
                                                       {"error_vs_interactions", 2 * measures},
                                                       {"cost_model", 3}};
  for (const auto& [figure, traces] : expected) {
    ASSERT_TRUE(status["figures"].contains(figure)) << figure << " was not drawn";
    EXPECT_EQ(status["figures"][figure]["traces"].get<std::size_t>(), traces) << figure;
    for (const Json& points : status["figures"][figure]["points"]) {
      EXPECT_GT(points.get<int>(), 0) << figure << " has a trace without data";
    }
  }
  EXPECT_EQ(status["figures"]["fig4"]["points"][0].get<int>(), 36);  // every cell of the grid
  EXPECT_EQ(status["figures"]["error_vs_time"]["points"][0].get<int>(), 36);

  // The discretized scene of Fig. 2's point about its wall probe: the route's picture, shown.
  const Json scene = figure_status(dom, "scene-status");
  ASSERT_TRUE(scene.is_object()) << "the page wrote no scene status";
  EXPECT_EQ(scene["state"], "drawn") << scene.dump();
  const std::int64_t point = report["figures"]["fig2"]["index"];
  EXPECT_EQ(scene["point"].get<std::int64_t>(), point);
  EXPECT_EQ(scene["probe"], 0);
  const auto svg = client.Get((sweep + "/points/" + std::to_string(point) + "/scene.svg").c_str());
  ASSERT_TRUE(svg);
  ASSERT_EQ(svg->status, 200) << svg->body;
  const auto particles = test_support::count_elements(svg->body, "circle", "particle");
  EXPECT_GT(particles, 0u);
  EXPECT_EQ(scene["particles"].get<std::size_t>(), particles);
  EXPECT_EQ(scene["faces"].get<std::size_t>(),
            test_support::count_elements(svg->body, "line", "face"));

  const std::filesystem::path shots = SPHBIM_SCREENSHOT_DIR;
  std::filesystem::create_directories(shots);
  const auto png = shots / "page.png";
  std::filesystem::remove(png);
  run_capture(
      chromium((dir.path() / "chromium-shot").string(), "--screenshot=" + png.string(), url));
  ASSERT_TRUE(std::filesystem::exists(png));
  EXPECT_GT(std::filesystem::file_size(png), 50'000u);
  std::printf("screenshot: %s\n", png.c_str());
}

}  // namespace
}  // namespace sphbim::report
