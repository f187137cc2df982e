// Validation: a bad scene is refused before any work with InvalidScene naming its key.
#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <ostream>
#include <string>

#include "sphbim/sphbim.hpp"
#include "tolerance.hpp"

namespace sphbim::test {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

/// The key thrown by `f`, or "(nothing thrown)". Keys may carry an index or a component after
/// the named entry (e.g. "probes.d_over_R[1]"), so tests compare the prefix.
std::string thrown_key(const std::function<void()>& f) {
  try {
    f();
  } catch (const InvalidScene& e) {
    EXPECT_NE(std::string(e.what()).find(e.key()), std::string::npos)
        << "the message names the key: " << e.what();
    return e.key();
  }
  return "(nothing thrown)";
}

::testing::AssertionResult names_key(const std::string& key, const std::string& expected) {
  if (key.rfind(expected, 0) == 0 && (key.size() == expected.size() ||
                                      key[expected.size()] == '[' || key[expected.size()] == '.')) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << "key \"" << key << "\", expected \"" << expected << "\"";
}

struct BadCase {
  std::string name;
  std::function<void(Scene&)> spoil;
  std::string key;
  friend void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }
};

class InvalidSceneTest : public ::testing::TestWithParam<BadCase> {};

TEST_P(InvalidSceneTest, IsRefusedBeforeAnyWorkWithItsKey) {
  Scene scene;
  GetParam().spoil(scene);
  EXPECT_TRUE(names_key(thrown_key([&] { validate(scene); }), GetParam().key));
  EXPECT_TRUE(names_key(thrown_key([&] { evaluate(scene); }), GetParam().key));
  Evaluator evaluator;
  EXPECT_TRUE(names_key(thrown_key([&] { evaluator.evaluate(scene); }), GetParam().key));
  const WorkCounters& c = evaluator.counters();
  EXPECT_EQ(c.particles_generated + c.faces_generated + c.fluid_discrete + c.boundary_discrete +
                c.fluid_exact + c.boundary_exact,
            0);
}

std::vector<BadCase> bad_cases() {
  std::vector<BadCase> cases;
  const std::pair<const char*, double> bad_spacings[] = {
      {"zero", 0.0}, {"negative", -1.0}, {"nan", kNaN}, {"inf", kInf}};
  for (const auto& [label, v] : bad_spacings) {
    cases.push_back({std::string("R_over_dx_") + label,
                     [v = v](Scene& s) { s.particles.R_over_dx = v; }, "particles.R_over_dx"});
    cases.push_back({std::string("R_over_dl_") + label,
                     [v = v](Scene& s) { s.faces.R_over_dl = v; }, "faces.R_over_dl"});
    cases.push_back(
        {std::string("kernel_R_") + label, [v = v](Scene& s) { s.kernel.R = v; }, "kernel.R"});
  }
  const std::pair<const char*, double> bad_probes[] = {
      {"below", -0.1}, {"above", 1.1}, {"nan", kNaN}, {"inf", kInf}, {"tiny_below", -1e-300}};
  for (const auto& [label, v] : bad_probes) {
    cases.push_back({std::string("probe_") + label,
                     [v = v](Scene& s) {
                       s.probes = NormalProbes{{0.0, v, 0.5}};
                     },
                     "probes.d_over_R"});
  }
  cases.push_back({"dimension_1", [](Scene& s) { s.dimension = 1; }, "dimension"});
  cases.push_back({"dimension_4", [](Scene& s) { s.dimension = 4; }, "dimension"});
  cases.push_back({"sigma_negative", [](Scene& s) { s.particles.disorder.sigma = -0.1; },
                   "particles.disorder.sigma"});
  cases.push_back({"sigma_nan", [](Scene& s) { s.particles.disorder.sigma = kNaN; },
                   "particles.disorder.sigma"});
  cases.push_back({"realizations_zero",
                   [](Scene& s) {
                     s.particles.disorder.sigma = 0.05;
                     s.particles.disorder.realizations = 0;
                   },
                   "particles.disorder.realizations"});
  cases.push_back({"points_per_face_zero", [](Scene& s) { s.faces.points_per_face = 0; },
                   "faces.points_per_face"});
  cases.push_back({"lattice_offset_nan",
                   [](Scene& s) { s.particles.offset = Vec3(kNaN, 0.0, 0.0); },
                   "particles.offset"});
  cases.push_back({"face_offset_inf", [](Scene& s) { s.faces.offset = kInf; }, "faces.offset"});
  cases.push_back({"field_nan",
                   [](Scene& s) {
                     s.quantity = Gradient{AffineField{kNaN, Vec3Param(1, 0, 0)}};
                   },
                   "field"});
  cases.push_back({"too_many_particles_for_the_default_cap",
                   [](Scene& s) { s.particles.R_over_dx = 1e5; }, "particles.R_over_dx"});
  cases.push_back({"too_many_faces_for_the_default_cap", [](Scene& s) { s.faces.R_over_dl = 1e9; },
                   "faces.R_over_dl"});
  cases.push_back({"too_many_realizations",
                   [](Scene& s) {
                     s.particles.disorder.sigma = 0.05;
                     s.particles.disorder.realizations = Limits{}.max_realizations + 1;
                   },
                   "particles.disorder.realizations"});
  return cases;
}

INSTANTIATE_TEST_SUITE_P(BadScenes, InvalidSceneTest, ::testing::ValuesIn(bad_cases()),
                         [](const ::testing::TestParamInfo<BadCase>& tp) { return tp.param.name; });

TEST(Validation, ParticleCapIsCheckedBeforeAnyWork) {
  Limits limits;
  limits.max_particles = 1000;
  Scene scene;
  scene.particles.R_over_dx = 100;  // ~15700 particles in the support of the wall probe
  EXPECT_TRUE(names_key(thrown_key([&] { validate(scene, limits); }), "particles.R_over_dx"));
  EXPECT_TRUE(names_key(thrown_key([&] { evaluate(scene, limits); }), "particles.R_over_dx"));
  EvaluatorOptions options;
  options.limits = limits;
  Evaluator evaluator(options);
  EXPECT_TRUE(names_key(thrown_key([&] { evaluator.evaluate(scene); }), "particles.R_over_dx"));
  EXPECT_EQ(evaluator.counters().particles_generated, 0);
  EXPECT_EQ(evaluator.counters().fluid_discrete, 0);
  // Under the cap the same scene is fine.
  scene.particles.R_over_dx = 10;
  EXPECT_NO_THROW(evaluator.evaluate(scene));
}

/// The message of the InvalidScene `f` throws, or "(nothing thrown)".
std::string thrown_message(const std::function<void()>& f) {
  try {
    f();
  } catch (const InvalidScene& e) {
    return e.what();
  }
  return "(nothing thrown)";
}

// Estimates far beyond any integer type are written in three digits (a fuzzer found the
// conversion of 6e93 sites to an integer, which is undefined).
TEST(Validation, EstimatesBeyondIntegersAreWrittenInThreeDigits) {
  Scene scene;
  scene.particles.R_over_dx = 5.5e46;
  const std::string sites = thrown_message([&] { validate(scene); });
  EXPECT_NE(sites.find("particles.R_over_dx: needs about 6."), std::string::npos) << sites;
  EXPECT_NE(sites.find("e+93 particles"), std::string::npos) << sites;
  scene.particles.R_over_dx = 100;  // ~2e4 sites, written whole
  Limits limits;
  limits.max_particles = 1000;
  const std::string whole = thrown_message([&] { validate(scene, limits); });
  EXPECT_NE(whole.find("needs about 2"), std::string::npos) << whole;
  EXPECT_EQ(whole.find("e+"), std::string::npos) << whole;
  // |phi| = e^1000 = 1e434 in the support of the wall probe.
  scene.particles.R_over_dx = 10;
  scene.quantity = Gradient{ExponentialField{1.0, Vec3Param(1000, 0, 0)}};
  const std::string field = thrown_message([&] { validate(scene); });
  EXPECT_NE(field.find("|phi| reaches about 1e434 "), std::string::npos) << field;
}

TEST(Validation, AcceptsValidScenes) {
  Scene scene;
  EXPECT_NO_THROW(validate(scene));
  scene.probes = NormalProbes{{0.0, 1.0}};
  scene.particles.disorder.sigma = 0.05;
  scene.particles.disorder.realizations = 10;
  scene.faces.points_per_face = 5;
  EXPECT_NO_THROW(validate(scene));
  EXPECT_NO_THROW(evaluate(scene));
}

TEST(Validation, EngineVersionIsNamed) {
  EXPECT_FALSE(std::string(engine_version()).empty());
}

}  // namespace
}  // namespace sphbim::test
