// Sweep specs: expansion order, generators, limits, refusals naming the key, the point hash.

#include "io/sweep_spec.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "io/scene_json.hpp"
#include "sphbim/evaluator.hpp"
#include "test_support.hpp"

namespace sphbim::io {
namespace {

using test::kFewUlps;
using test::near;

using test::error_of;

SweepSpec spec_of(const char* text, const SweepLimits& limits = {}) {
  return sweep_from_json(Json::parse(text), limits);
}

std::vector<double> values_of(const SweepSpec& spec, std::size_t axis = 0) {
  std::vector<double> values;
  for (const Json& v : spec.axes.at(axis).values) values.push_back(v.get<double>());
  return values;
}

TEST(SweepSpec, ProductVariesTheLastAxisFastest) {
  const auto spec = spec_of(R"({"axes": [
      {"key": "particles.R_over_dx", "list": [2, 3]},
      {"key": "faces.R_over_dl", "list": [1, 2, 4]}]})");
  EXPECT_EQ(spec.combine, Combine::product);
  ASSERT_EQ(point_count(spec), 6);
  const auto points = expand_points(spec);
  ASSERT_EQ(points.size(), 6u);
  const double expected[6][2] = {{2, 1}, {2, 2}, {2, 4}, {3, 1}, {3, 2}, {3, 4}};
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_EQ(points[i].index, static_cast<std::int64_t>(i));
    EXPECT_EQ(points[i].parameters["particles.R_over_dx"], expected[i][0]);
    EXPECT_EQ(points[i].parameters["faces.R_over_dl"], expected[i][1]);
    EXPECT_EQ(points[i].scene["particles"]["R_over_dx"], expected[i][0]);
    EXPECT_EQ(points[i].scene["faces"]["R_over_dl"], expected[i][1]);
    EXPECT_EQ(points[i].scene, point_at(spec, points[i].index).scene);
  }
}

TEST(SweepSpec, ValuesAreSetIntoTheBaseKeepingItsOtherKeys) {
  const auto spec = spec_of(R"({"base": {"particles": {"offset": [0, 0]}, "operator": "symmetric"},
                                "axes": [{"key": "particles.R_over_dx", "list": [5]}]})");
  const Scene s = scene_of_point(point_at(spec, 0));
  EXPECT_EQ(s.particles.R_over_dx, 5.0);
  EXPECT_EQ(s.particles.offset.x(), 0.0);
  EXPECT_EQ(s.op, Operator::symmetric);
}

TEST(SweepSpec, ZipPairsTheAxes) {
  const auto spec = spec_of(R"({"combine": "zip", "axes": [
      {"key": "particles.R_over_dx", "list": [2, 3, 4]},
      {"key": "faces.R_over_dl", "list": [1, 2, 4]}]})");
  ASSERT_EQ(point_count(spec), 3);
  const auto points = expand_points(spec);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(points[i].parameters["particles.R_over_dx"], spec.axes[0].values[i]);
    EXPECT_EQ(points[i].parameters["faces.R_over_dl"], spec.axes[1].values[i]);
  }
}

TEST(SweepSpec, ZipOfUnequalLengthsIsRefused) {
  const auto e = error_of([] {
    spec_of(R"({"combine": "zip", "axes": [
      {"key": "particles.R_over_dx", "list": [2, 3, 4]},
      {"key": "faces.R_over_dl", "list": [1, 2]}]})");
  });
  EXPECT_EQ(e.key(), "axes[1]") << e.what();
  EXPECT_NE(std::string(e.what()).find("equal lengths"), std::string::npos) << e.what();
}

TEST(SweepSpec, NoAxesIsOnePointTheBase) {
  const auto spec = spec_of(R"({"base": {"faces": {"R_over_dl": 3}}})");
  ASSERT_EQ(point_count(spec), 1);
  EXPECT_EQ(expand_points(spec)[0].scene, Json::parse(R"({"faces": {"R_over_dl": 3}})"));
}

TEST(SweepSpec, LinspaceEndsExactlyAtStop) {
  const auto spec = spec_of(
      R"({"axes": [{"key": "kernel.R", "linspace": {"start": 1, "stop": 2, "count": 5}}]})");
  const auto v = values_of(spec);
  ASSERT_EQ(v.size(), 5u);
  for (std::size_t i = 0; i < v.size(); ++i)
    EXPECT_TRUE(near(v[i], 1 + 0.25 * static_cast<double>(i), 0, kFewUlps));
  EXPECT_EQ(v.back(), 2.0);
}

TEST(SweepSpec, LinspaceOfOneIsTheStart) {
  const auto spec = spec_of(
      R"({"axes": [{"key": "kernel.R", "linspace": {"start": 3, "stop": 9, "count": 1}}]})");
  EXPECT_EQ(values_of(spec), std::vector<double>{3.0});
}

TEST(SweepSpec, LogspaceIsPowersOfTen) {
  const auto spec = spec_of(
      R"({"axes": [{"key": "kernel.R", "logspace": {"start": -1, "stop": 2, "count": 4}}]})");
  const auto v = values_of(spec);
  const double expected[] = {0.1, 1, 10, 100};
  ASSERT_EQ(v.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_TRUE(near(v[i], expected[i], 0, kFewUlps));
}

TEST(SweepSpec, GeometricRefinement) {
  const auto spec = spec_of(
      R"({"axes": [{"key": "particles.R_over_dx", "geometric": {"start": 2, "ratio": 2, "count": 6}}]})");
  EXPECT_EQ(values_of(spec), (std::vector<double>{2, 4, 8, 16, 32, 64}));
}

TEST(SweepSpec, IntegerKeysAcceptIntegralGeneratedValues) {
  const auto spec = spec_of(R"({"axes": [{"key": "particles.disorder.realizations",
                                          "linspace": {"start": 1, "stop": 3, "count": 3}}]})");
  EXPECT_EQ(scene_of_point(point_at(spec, 2)).particles.disorder.realizations, 3);
}

TEST(SweepSpec, PointCountAboveTheLimitIsRefused) {
  const auto e = error_of([] {
    spec_of(R"({"axes": [
      {"key": "particles.R_over_dx", "linspace": {"start": 2, "stop": 4, "count": 100}},
      {"key": "faces.R_over_dl", "linspace": {"start": 2, "stop": 4, "count": 100}}]})",
            {5000});
  });
  EXPECT_EQ(e.key(), "axes") << e.what();
  EXPECT_NE(std::string(e.what()).find("10000 points"), std::string::npos) << e.what();
}

TEST(SweepSpec, PointCountThatOverflowsIsRefused) {
  // 1000^7 = 1e21 does not fit in 64 bits: the count saturates instead of wrapping.
  std::string axes;
  const char* keys[] = {
      "particles.R_over_dx", "faces.R_over_dl",          "kernel.R", "origin_along_wall",
      "faces.offset",        "particles.disorder.sigma", "field.c"};
  for (const char* key : keys) {
    axes += std::string(axes.empty() ? "" : ",") + R"({"key": ")" + key +
            R"(", "geometric": {"start": 1, "ratio": 1, "count": 1000}})";
  }
  const std::string text = R"({"axes": [)" + axes + "]}";
  const auto e = error_of([&] { spec_of(text.c_str(), {1000}); });
  EXPECT_EQ(e.key(), "axes") << e.what();
}

TEST(SweepSpec, GeneratorCountAboveTheLimitIsRefusedBeforeExpansion) {
  const auto e = error_of([] {
    spec_of(R"({"axes": [{"key": "kernel.R",
                          "linspace": {"start": 1, "stop": 2, "count": 1000000000000}}]})");
  });
  EXPECT_EQ(e.key(), "axes[0].linspace.count") << e.what();
}

struct SpecRefusal {
  std::string text;
  std::string key;
  std::string message;
};
void PrintTo(const SpecRefusal& c, std::ostream* os) {
  *os << c.text;
}

class SweepSpecRefusal : public ::testing::TestWithParam<SpecRefusal> {};

TEST_P(SweepSpecRefusal, NamesTheKey) {
  const auto& c = GetParam();
  const auto e = error_of([&] { sweep_from_json(Json::parse(c.text)); });
  EXPECT_EQ(e.key(), c.key) << e.what();
  EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
}

INSTANTIATE_TEST_SUITE_P(
    Refusals, SweepSpecRefusal,
    ::testing::Values(
        SpecRefusal{R"({"axis": []})", "axis", "unknown key"},
        SpecRefusal{R"({"combine": "cartesian"})", "combine", "unknown value"},
        SpecRefusal{R"({"base": []})", "base", "expected an object"},
        SpecRefusal{R"({"base": {"particles": {"R_over_dxx": 2}}})", "base.particles.R_over_dxx",
                    "unknown key"},
        SpecRefusal{R"({"axes": {}})", "axes", "expected an array"},
        SpecRefusal{R"({"axes": [{"list": [1]}]})", "axes[0].key", "is required"},
        SpecRefusal{R"({"axes": [{"key": "kernel.R", "list": [1], "step": 2}]})", "axes[0].step",
                    "unknown key"},
        SpecRefusal{R"({"axes": [{"key": "kernel.R"}]})", "axes[0]", "exactly one of"},
        SpecRefusal{R"({"axes": [{"key": "kernel.R", "list": [1],
                                  "logspace": {"start": 0, "stop": 1, "count": 2}}]})",
                    "axes[0]", "exactly one of"},
        SpecRefusal{R"({"axes": [{"key": "kernel.R", "list": []}]})", "axes[0].list",
                    "at least one"},
        SpecRefusal{R"({"axes": [{"key": "kernel.R", "linspace": {"start": 1, "count": 2}}]})",
                    "axes[0].linspace.stop", "is required"},
        SpecRefusal{R"({"axes": [{"key": "kernel.R",
                                  "linspace": {"start": 1, "stop": 2, "count": 0}}]})",
                    "axes[0].linspace.count", "must be in"},
        SpecRefusal{R"({"axes": [{"key": "kernel.R",
                                  "logspace": {"start": 1, "stop": 400, "count": 2}}]})",
                    "axes[0].logspace", "overflows"},
        SpecRefusal{R"({"axes": [{"key": "particles.R_over_dxx", "list": [2]}]})", "axes[0].key",
                    "not a scene key"},
        SpecRefusal{R"({"axes": [{"key": "nonsense.deep.key", "list": [2]}]})", "axes[0].key",
                    "not a scene key"},
        SpecRefusal{R"({"axes": [{"key": "operator.x", "list": [2]}]})", "axes[0].key",
                    "not an object"},
        SpecRefusal{R"({"axes": [{"key": "kernel..R", "list": [2]}]})", "axes[0].key",
                    "dotted scene key"},
        SpecRefusal{R"({"axes": [{"key": "kernel.R", "list": [1]},
                                 {"key": "kernel", "list": [{}]}]})",
                    "axes[1].key", "overlaps"},
        SpecRefusal{R"({"axes": [{"key": "particles.R_over_dx", "list": [2, "x"]}]})", "axes[0]",
                    "expected a number"},
        SpecRefusal{R"({"axes": [{"key": "particles.disorder", "list": [{"sigmaa": 1}]}]})",
                    "axes[0]", "particles.disorder.sigmaa"},
        SpecRefusal{R"({"axes": [{"key": "particles.R_over_dx", "list": [2, -1]}]})", "axes[0]",
                    "particles.R_over_dx"}));

TEST(SweepSpec, BadPointNamesThePointAndItsParameters) {
  const SweepSpec spec = spec_of(R"({"axes": [{"key": "faces.R_over_dl", "list": [2, 4]}]})");
  SweepPoint point = point_at(spec, 1);
  point.scene["faces"]["R_over_dl"] = -4;
  const auto e = error_of([&] { scene_of_point(point); });
  EXPECT_EQ(e.key(), "points[1]");
  EXPECT_NE(std::string(e.what()).find("faces.R_over_dl"), std::string::npos) << e.what();
}

/// The shape of a spec's results: statistics columns exactly when some point draws several
/// disordered realizations, checked against the points themselves.
bool shape_of_points(const SweepSpec& spec) {
  bool any = false;
  for (const SweepPoint& p : expand_points(spec))
    any = any || result_shape(scene_of_point(p)).statistics;
  return any;
}

TEST(ResultShapeOfASweep, StatisticsWhereSomePointHasSeveralDisorderedRealizations) {
  const char* sigma = R"({"key": "particles.disorder.sigma", "list": [0, 0.02]})";
  const char* realizations = R"({"key": "particles.disorder.realizations", "list": [10, 1]})";
  const char* refine = R"({"key": "particles.R_over_dx", "list": [2, 3]})";
  struct Case {
    std::string spec;
    bool statistics;
  };
  const std::vector<Case> cases = {
      {R"({"axes": [)" + std::string(refine) + "]}", false},
      {R"({"base": {"particles": {"disorder": {"sigma": 0.02, "realizations": 5}}}, "axes": [)" +
           std::string(refine) + "]}",
       true},
      {R"({"base": {"particles": {"disorder": {"realizations": 5}}}, "axes": [)" +
           std::string(refine) + "]}",
       false},  // sigma = 0: one realization
      // sigma from one axis, realizations from another: the product meets (0.02, 10) ...
      {R"({"axes": [)" + std::string(sigma) + "," + realizations + "," + refine + "]}", true},
      // ... the zip pairs (0, 10) and (0.02, 1) only.
      {R"({"combine": "zip", "axes": [)" + std::string(sigma) + "," + realizations + "]}", false},
      {R"({"axes": [{"key": "particles.disorder", "list": [{"sigma": 0.02}, {"sigma": 0.01,
          "realizations": 3}]}]})",
       true},
  };
  for (const Case& c : cases) {
    const SweepSpec spec = sweep_from_json(Json::parse(c.spec));
    EXPECT_EQ(result_shape(spec).statistics, c.statistics) << c.spec;
    EXPECT_EQ(shape_of_points(spec), c.statistics) << c.spec;
  }
}

TEST(ResultShapeOfASweep, ThreeDWhereSomePointIs3d) {
  const std::pair<const char*, bool> cases[] = {
      {R"({"axes": [{"key": "particles.R_over_dx", "list": [2, 3]}]})", false},
      {R"({"base": {"dimension": 3}, "axes": [{"key": "particles.R_over_dx", "list": [2]}]})",
       true},
      {R"({"axes": [{"key": "dimension", "list": [2, 3]}]})", true},
      {R"({"base": {"dimension": 3}, "axes": [{"key": "dimension", "list": [2]}]})", false}};
  for (const auto& [text, three_d] : cases) {
    const SweepSpec spec = sweep_from_json(Json::parse(text));
    bool any = false;
    for (const SweepPoint& p : expand_points(spec))
      any = any || result_shape(scene_of_point(p)).three_d;
    EXPECT_EQ(any, three_d) << text;
    EXPECT_EQ(result_shape(spec).three_d, three_d) << text;
  }
}

TEST(PointHash, IsStableAndHex) {
  const Scene a = scene_from_json(Json::object());
  const Scene b = scene_from_json(scene_to_json(Scene{}));
  const std::string h = point_hash(a);
  EXPECT_EQ(h.size(), 64u);
  EXPECT_EQ(h.find_first_not_of("0123456789abcdef"), std::string::npos);
  EXPECT_EQ(h, point_hash(a));
  EXPECT_EQ(h, point_hash(b));  // written differently, the same scene
}

TEST(PointHash, IsTheSha256OfTheCanonicalTextAndTheEngineVersion) {
  // A stored result is reused only by the engine version that computed it: the hash of the
  // default scene, whose canonical text scene_json_test.cpp pins, under engine version 0.4.0:
  // hashlib.sha256((text + "0.4.0").encode()) in Python, from the text `sphbim eval` echoes (the
  // same computation gives 0.3.0's 071c9e5d...e903, the value this test held before).
  ASSERT_STREQ(engine_version(), "0.4.0");
  EXPECT_EQ(point_hash(Scene{}),
            "be57b68b3c38fca03148d15455acb89cc6e2d79ea12ded1febcc0148a383fc34");
  EXPECT_EQ(point_hash_of_text(scene_to_json(Scene{}).dump()), point_hash(Scene{}));
}

TEST(PointHash, ChangesWithAnyValue) {
  const std::string base = point_hash(Scene{});
  Scene s;
  s.particles.R_over_dx = std::nextafter(s.particles.R_over_dx, 10.0);  // one ulp
  EXPECT_NE(point_hash(s), base);
  s = Scene{};
  s.particles.disorder.seed = 2;
  EXPECT_NE(point_hash(s), base);
  s = Scene{};
  s.outputs.E_smooth = false;
  EXPECT_NE(point_hash(s), base);
}

/// PointTexts against the full path (point_at, scene_of_point, scene_to_json, dump) on
/// every point: the same scene text, parameters text and hash.
void expect_texts_match_the_full_parse(const char* text) {
  const SweepSpec spec = spec_of(text);
  const auto texts = PointTexts::make(spec);
  ASSERT_TRUE(texts) << text;
  std::string scene, parameters;
  for (std::int64_t i = 0; i < point_count(spec); ++i) {
    const SweepPoint point = point_at(spec, i);
    const Scene parsed = scene_of_point(point);
    ASSERT_TRUE(texts->write(i, scene, parameters)) << text << " point " << i;
    EXPECT_EQ(scene, scene_to_json(parsed).dump()) << text << " point " << i;
    EXPECT_EQ(parameters, point.parameters.dump()) << text << " point " << i;
    EXPECT_EQ(point_hash_of_text(scene), point_hash(parsed)) << text << " point " << i;
  }
}

TEST(PointTexts, EqualTheFullParseOnEveryNumberKey) {
  // Integers, fractions, powers and negative values; a base with other keys set.
  expect_texts_match_the_full_parse(
      R"({"axes": [{"key": "particles.R_over_dx", "list": [2, 3.5, 4, 1e1]},
                   {"key": "faces.R_over_dl", "linspace": {"start": 1, "stop": 7, "count": 7}}]})");
  expect_texts_match_the_full_parse(
      R"({"base": {"dimension": 2, "field": {"type": "quadratic", "c": 2},
                   "particles": {"disorder": {"sigma": 0.1, "realizations": 2}}},
          "combine": "zip",
          "axes": [{"key": "kernel.R", "logspace": {"start": -1, "stop": 1, "count": 5}},
                   {"key": "particles.disorder.sigma", "list": [0, 0.01, 0.02, 0.3, 1]},
                   {"key": "origin_along_wall", "list": [-1e6, -2.5, 0, 1e-300, 123456789]}]})");
  expect_texts_match_the_full_parse(
      R"({"base": {"faces": {"points_per_face": 3}, "probes": {"d_over_R": [0, 0.5]}},
          "axes": [{"key": "faces.offset", "geometric": {"start": 0.001, "ratio": 3, "count": 6}},
                   {"key": "faces.R_over_dl", "list": [0.5, 16]}]})");
  expect_texts_match_the_full_parse(R"({"base": {"kernel": {"R": 2}}})");  // no axes: the base
}

TEST(PointTexts, KeysThatNeedTheFullParseAreLeftToIt) {
  EXPECT_FALSE(PointTexts::make(spec_of(R"({"axes": [{"key": "dimension", "list": [2]}]})")));
  EXPECT_FALSE(PointTexts::make(spec_of(
      R"({"axes": [{"key": "particles.R_over_dx", "list": [2]},
                   {"key": "particles.disorder.seed", "list": [1, 2]}]})")));
  EXPECT_FALSE(PointTexts::make(spec_of(R"({"axes": [{"key": "field.c", "list": [1, 2]}]})")));
}

TEST(PointTexts, APointThatDoesNotValidateIsLeftToTheFullParse) {
  Limits limits;
  limits.max_particles = 2000;  // R/dx = 64 needs more particles than that
  const SweepSpec spec = spec_of(R"({"axes": [{"key": "particles.R_over_dx", "list": [2, 64]}]})");
  const auto texts = PointTexts::make(spec, limits);
  ASSERT_TRUE(texts);
  std::string scene, parameters;
  EXPECT_TRUE(texts->write(0, scene, parameters));
  EXPECT_FALSE(texts->write(1, scene, parameters));
  EXPECT_THROW(scene_of_point(point_at(spec, 1), limits), InputError);
}

}  // namespace
}  // namespace sphbim::io
