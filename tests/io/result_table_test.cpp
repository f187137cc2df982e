// Flat result rows and CSV: columns, statistics spread over columns, RFC 4180 quoting.

#include "io/result_table.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <set>

namespace sphbim::io {
namespace {

constexpr ResultShape kPlain{.statistics = false};
constexpr ResultShape kStatistics{.statistics = true};

TEST(ResultColumns, FixedOrderAndUnique) {
  for (const ResultShape shape : {kPlain, kStatistics}) {
    const auto& c = result_columns(shape);
    ASSERT_FALSE(c.empty());
    EXPECT_EQ(c.front(), "d_over_R");
    EXPECT_EQ(c.back(), "realizations");
    EXPECT_EQ(std::set<std::string>(c.begin(), c.end()).size(), c.size());
    for (const char* name :
         {"gamma", "fluid_exact", "boundary_discrete", "E_dx", "E_dl", "E_smooth", "particles",
          "runs", "faces", "fluid_seconds", "boundary_seconds"}) {
      EXPECT_NE(std::find(c.begin(), c.end(), name), c.end()) << name;
    }
  }
}

TEST(ResultColumns, PlainResultsHaveNoStatistics) {
  const std::vector<std::string> expected = {
      "d_over_R",       "position_x",       "position_y",        "gamma", "fluid_exact",
      "fluid_discrete", "boundary_exact",   "boundary_discrete", "E_dx",  "E_dl",
      "E_discr",        "E_smooth",         "particles",         "runs",  "faces",
      "fluid_seconds",  "boundary_seconds", "realizations"};
  EXPECT_EQ(result_columns(kPlain), expected);
}

TEST(ResultColumns, StatisticsOnlyForTheErrorsTheDisorderMoves) {
  // E_dl (faces) and E_smooth (the continuous integral) do not depend on the particles: their
  // statistics would be empty in every row, so there are no such columns.
  const std::vector<std::string> expected = {
      "d_over_R",       "position_x",       "position_y",        "gamma",       "fluid_exact",
      "fluid_discrete", "boundary_exact",   "boundary_discrete", "E_dx",        "E_dl",
      "E_discr",        "E_smooth",         "E_dx_std",          "E_dx_rms",    "E_dx_min",
      "E_dx_max",       "E_dx_stderr",      "E_discr_std",       "E_discr_rms", "E_discr_min",
      "E_discr_max",    "E_discr_stderr",   "particles",         "runs",        "faces",
      "fluid_seconds",  "boundary_seconds", "realizations"};
  EXPECT_EQ(result_columns(kStatistics), expected);
}

TEST(ResultColumns, A3dShapeHasPositionZBesideY) {
  for (const bool statistics : {false, true}) {
    std::vector<std::string> expected = result_columns({.statistics = statistics});
    expected.insert(expected.begin() + 3, "position_z");
    EXPECT_EQ(result_columns({.statistics = statistics, .three_d = true}), expected);
  }
  Scene scene;
  EXPECT_FALSE(result_shape(scene).three_d);
  scene.dimension = 3;
  EXPECT_TRUE(result_shape(scene).three_d);
}

TEST(ResultShape, StatisticsNeedDisorderAndSeveralRealizations) {
  Scene scene;
  EXPECT_FALSE(result_shape(scene).statistics);
  scene.particles.disorder.realizations = 10;  // sigma = 0 evaluates one realization
  EXPECT_FALSE(result_shape(scene).statistics);
  scene.particles.disorder.sigma = 0.02;
  EXPECT_TRUE(result_shape(scene).statistics);
  scene.particles.disorder.realizations = 1;
  EXPECT_FALSE(result_shape(scene).statistics);
}

const Json kResult = Json::parse(R"({"probes": [
  {"d_over_R": 0, "gamma": 0.5, "exact_gradient": 1,
   "fluid": {"exact": 0.9, "discrete": 0.91, "exact_error_estimate": 0},
   "boundary": {"exact": 0.1, "discrete": null, "exact_error_estimate": 0},
   "errors": {"E_dl": 0.001, "E_dx": {"mean": 0.5, "std": 0.1, "rms": 0.51, "min": 0.2,
              "max": 0.8, "stderr": 0.01, "count": 100, "undefined": 0}, "E_discr": null},
   "cost": {"particles": 50, "faces": 4, "fluid_seconds": 0.5, "boundary_seconds": 0.25,
            "realizations": 100, "fluid_reused": false, "boundary_reused": true}},
  {"d_over_R": 0.5, "gamma": 0.97, "errors": {}, "cost": {}}]})");

TEST(FlattenResult, OneRowPerProbeWithParameters) {
  const auto rows = flatten_result({{"faces.R_over_dl", 2}}, kResult, kStatistics);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0]["faces.R_over_dl"], 2);
  EXPECT_EQ(rows[1]["faces.R_over_dl"], 2);
  EXPECT_EQ(rows[1]["d_over_R"], 0.5);
}

TEST(FlattenResult, NumbersStatisticsAndNulls) {
  const Json row = flatten_result(Json::object(), kResult, kStatistics)[0];
  EXPECT_EQ(row["fluid_discrete"], 0.91);
  EXPECT_TRUE(row["boundary_discrete"].is_null());
  EXPECT_EQ(row["E_dl"], 0.001);
  EXPECT_EQ(row["E_dx"], 0.5);  // the mean
  EXPECT_EQ(row["E_dx_std"], 0.1);
  EXPECT_EQ(row["E_dx_stderr"], 0.01);
  EXPECT_TRUE(row["E_discr"].is_null());      // undefined
  EXPECT_TRUE(row["E_discr_std"].is_null());  // ... and so are its statistics
  EXPECT_TRUE(row["E_smooth"].is_null());     // not requested
  EXPECT_EQ(row["realizations"], 100);
  EXPECT_EQ(row.size(), result_columns(kStatistics).size());
  for (const auto& column : result_columns(kStatistics))
    EXPECT_TRUE(row.contains(column)) << column;
}

TEST(FlattenResult, ARowHoldsExactlyTheColumnsOfItsShape) {
  // Without statistics the mean still fills E_dx, and no statistics key is written.
  const Json row = flatten_result({{"faces.R_over_dl", 2}}, kResult, kPlain)[0];
  EXPECT_EQ(row["E_dx"], 0.5);
  EXPECT_FALSE(row.contains("E_dx_std"));
  EXPECT_EQ(row.size(), result_columns(kPlain).size() + 1);
  for (const auto& column : result_columns(kPlain)) EXPECT_TRUE(row.contains(column)) << column;
}

TEST(FlattenResult, ProbesWithAPositionFillItsColumns) {
  const Json result = Json::parse(R"({"probes": [
    {"d_over_R": 0.5, "position": [0.5, -0.25], "gamma": 1, "errors": {}, "cost": {},
     "vectors": {"exact_gradient": [1, 0]}}]})");
  const Json row = flatten_result(Json::object(), result, kPlain)[0];
  EXPECT_EQ(row["position_x"], 0.5);
  EXPECT_EQ(row["position_y"], -0.25);
  EXPECT_EQ(row["d_over_R"], 0.5);
  for (const auto& column : result_columns(kPlain)) EXPECT_TRUE(row.contains(column)) << column;
  EXPECT_EQ(csv_row({"d_over_R", "position_x", "position_y"}, row), "0.5,0.5,-0.25\n");
}

TEST(FlattenResult, ThreeDimensionalProbesFillXYAndZ) {
  // A 3D sweep's rows hold z; a 2D probe among them (an axis over the dimension) has z = 0.
  const Json result = Json::parse(R"({"probes": [
    {"d_over_R": 0.5, "position": [0.25, 1.5, -2], "gamma": 1, "errors": {}, "cost": {},
     "vectors": {"exact_gradient": [1, 0, 0]}},
    {"d_over_R": 0.5, "position": [0.25, 1.5], "gamma": 1, "errors": {}, "cost": {}}]})");
  const ResultShape three_d{.statistics = false, .three_d = true};
  const std::vector<Json> rows = flatten_result(Json::object(), result, three_d);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0]["position_x"], 0.25);
  EXPECT_EQ(rows[0]["position_y"], 1.5);
  EXPECT_EQ(rows[0]["position_z"], -2);
  EXPECT_EQ(rows[1]["position_z"], 0.0);
  EXPECT_EQ(rows[0].size(), result_columns(three_d).size());
  // A 2D sweep's rows have no z.
  EXPECT_FALSE(flatten_result(Json::object(), result, kPlain)[0].contains("position_z"));
}

TEST(FlattenResult, ProbesWithoutAPositionKeepTheirRow) {
  // A probe without a position (a result that left it out) keeps every column, the
  // coordinates empty.
  for (const Json& row : flatten_result(Json::object(), kResult, kStatistics)) {
    ASSERT_TRUE(row.contains("position_x"));
    ASSERT_TRUE(row.contains("position_y"));
    EXPECT_TRUE(row["position_x"].is_null());
    EXPECT_TRUE(row["position_y"].is_null());
    EXPECT_EQ(row.size(), result_columns(kStatistics).size());
  }
  EXPECT_EQ(csv_row({"d_over_R", "position_x", "position_y", "realizations"},
                    flatten_result(Json::object(), kResult, kPlain)[0]),
            "0,,,100\n");
}

TEST(Csv, HeaderAndRowsFollowTheColumns) {
  const std::vector<std::string> columns = {"a", "b", "c"};
  EXPECT_EQ(csv_header(columns), "a,b,c\n");
  EXPECT_EQ(csv_row(columns, {{"c", 3}, {"a", "x"}}), "x,,3\n");
  EXPECT_EQ(csv_row(columns, Json::object()), ",,\n");
}

TEST(Csv, QuotesFieldsThatNeedIt) {
  const std::vector<std::string> columns = {"v"};
  const auto cell = [&](const Json& v) { return csv_row(columns, {{"v", v}}); };
  EXPECT_EQ(cell("plain"), "plain\n");
  EXPECT_EQ(cell("a,b"), "\"a,b\"\n");
  EXPECT_EQ(cell("say \"hi\""), "\"say \"\"hi\"\"\"\n");
  EXPECT_EQ(cell("two\nlines"), "\"two\nlines\"\n");
  EXPECT_EQ(cell(Json::array({0, 0.5})), "\"[0,0.5]\"\n");
  EXPECT_EQ(csv_header({"x,y"}), "\"x,y\"\n");
}

TEST(Csv, NumbersAtFullPrecision) {
  const std::vector<std::string> columns = {"v"};
  const auto cell = [&](const Json& v) {
    std::string text = csv_row(columns, {{"v", v}});
    text.pop_back();
    return text;
  };
  EXPECT_EQ(cell(3), "3");
  EXPECT_EQ(cell(-7), "-7");
  EXPECT_EQ(cell(18446744073709551615ull), "18446744073709551615");
  EXPECT_EQ(cell(true), "true");
  EXPECT_EQ(cell(nullptr), "");
  EXPECT_EQ(cell(0.1), "0.10000000000000001");
  for (const double x : {0.1, 1.0 / 3.0, 6.02214076e23, -2.2250738585072014e-308}) {
    EXPECT_EQ(std::strtod(cell(x).c_str(), nullptr), x) << cell(x);  // round-trips exactly
  }
}

}  // namespace
}  // namespace sphbim::io
