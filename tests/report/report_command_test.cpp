// `sphbim report` run for real (SPHBIM_BINARY) on the
// three inputs — the JSON and CSV of a sweep and a service database of the same sweep — with
// its outputs: the summary, --json, --html; and bad input refused with status 2.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>

#include "io/result_table.hpp"
#include "io/sweep_spec.hpp"
#include "store/sweep_database.hpp"
#include "test_support.hpp"
#include "timed_sweep.hpp"

namespace sphbim::report {
namespace {

using Json = io::Json;

struct Outcome {
  int status = -1;
  std::string out;
};

/// Runs the report binary with `args` (shell words), standard output captured.
Outcome run_report(const std::string& args) {
  const std::string command = std::string(SPHBIM_BINARY) + " report " + args + " 2>/dev/null";
  Outcome run;
  FILE* pipe = ::popen(command.c_str(), "r");
  char buffer[65536];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;)
    run.out.append(buffer, n);
  const int status = ::pclose(pipe);
  run.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

Json small_spec() {
  return Json::parse(R"({"base": {"probes": {"d_over_R": [0, 0.5, 1]}},
    "axes": [{"key": "particles.R_over_dx", "list": [2, 3, 4, 6, 8]},
             {"key": "faces.R_over_dl", "list": [1, 1.5, 2, 3, 4]}]})");
}

/// The sweep written three ways, as `sphbim sweep --out` writes .json and .csv, and as the
/// service's database writer writes .db.
class ReportCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    const Json spec = small_spec();
    const Json document = test::timed_sweep(spec, test::report_timing(2e-5));
    json_ = dir_.write("sweep.json", document.dump());
    const io::SweepSpec parsed = io::sweep_from_json(spec);
    std::vector<std::string> columns;
    for (const auto& axis : parsed.axes) columns.push_back(axis.key);
    const io::ResultShape shape = io::result_shape(parsed);
    for (const auto& c : io::result_columns(shape)) columns.push_back(c);
    std::string csv = io::csv_header(columns);
    std::vector<Json> results;
    for (const Json& p : document["points"]) {
      for (const Json& row : io::flatten_result(p["parameters"], p["result"], shape)) {
        csv += io::csv_row(columns, row);
      }
      results.push_back(p["result"]);
    }
    csv_ = dir_.write("sweep.csv", csv);
    db_ = dir_.path() / "sweep.db";
    store::write_sweep_database(db_.string(), spec, io::expand_points(parsed), results);
  }

  test::TempDir dir_;
  std::filesystem::path json_, csv_, db_;
};

TEST_F(ReportCommand, SameReportFromJsonCsvAndDatabase) {
  const Outcome a = run_report(json_.string() + " --json --target 1e-2");
  const Outcome b = run_report(csv_.string() + " --json --target 1e-2");
  const Outcome c = run_report(db_.string() + " --json --target 1e-2");
  ASSERT_EQ(a.status, 0);
  ASSERT_EQ(b.status, 0);
  ASSERT_EQ(c.status, 0);
  const Json ja = Json::parse(a.out), jb = Json::parse(b.out), jc = Json::parse(c.out);
  EXPECT_EQ(ja["points"]["with_results"].get<int>(), 25);
  for (const char* key : {"point_table", "pareto", "cheapest", "figures", "table1_matches"}) {
    EXPECT_EQ(ja[key].dump(), jc[key].dump()) << key;
    // The CSV has no spec: its base scene is the default one, which this spec's base is too,
    // except for the probes, which Table I does not use.
    EXPECT_EQ(ja[key].dump(), jb[key].dump()) << key;
  }
  EXPECT_TRUE(ja["base_scene_known"].get<bool>());
  EXPECT_FALSE(jb["base_scene_known"].get<bool>());
}

TEST_F(ReportCommand, SummaryAndStaticHtml) {
  const auto html = dir_.path() / "report.html";
  const Outcome run = run_report(json_.string() + " --target 1e-3 --html " + html.string());
  ASSERT_EQ(run.status, 0);
  EXPECT_NE(run.out.find("cost model: t = "), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("Table I match per R/dx"), std::string::npos);
  EXPECT_NE(run.out.find("cheapest point for target 0.001"), std::string::npos);
  const std::string page = test::read_file(html);
  // Self-contained: Plotly, figures.js and the data inline, nothing fetched.
  EXPECT_NE(page.find("SphbimFigures.drawReport"), std::string::npos);
  EXPECT_NE(page.find("<script id=\"report-data\" type=\"application/json\">"), std::string::npos);
  EXPECT_EQ(page.find("<script src"), std::string::npos);
  EXPECT_EQ(page.find("<link"), std::string::npos);
  EXPECT_GT(page.size(), 1'000'000u);  // Plotly itself
}

TEST_F(ReportCommand, BadInputIsRefusedWithStatus2) {
  EXPECT_EQ(run_report((dir_.path() / "missing.json").string()).status, 2);
  EXPECT_EQ(run_report(dir_.write("bad.json", "{not json").string()).status, 2);
  EXPECT_EQ(run_report(dir_.write("x.txt", "").string()).status, 2);
  EXPECT_EQ(run_report(json_.string() + " --target -1").status, 2);
  EXPECT_EQ(run_report(json_.string() + " --fig2-point 1000").status, 2);
  EXPECT_EQ(run_report(db_.string() + " --sweep 99").status, 2);
  EXPECT_EQ(run_report(json_.string() + " --html /nonexistent/dir/x.html").status, 2);
}

}  // namespace
}  // namespace sphbim::report
