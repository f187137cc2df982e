// Scene <-> JSON: defaults, round trips of every key, and refusals that name the key.

#include "io/scene_json.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "sphbim/evaluator.hpp"
#include "test_support.hpp"

namespace sphbim::io {
namespace {

using test::error_of;

Json canonical(const Json& j) {
  return scene_to_json(scene_from_json(j));
}

TEST(SceneJson, EmptyObjectGivesTheEngineDefaults) {
  EXPECT_EQ(canonical(Json::object()), scene_to_json(Scene{}));
}

TEST(SceneJson, DefaultsAreThePapersScene) {
  const Json j = scene_to_json(Scene{});
  EXPECT_EQ(j["dimension"], 2);
  EXPECT_EQ(j["kernel"]["type"], "wendland_c2");
  EXPECT_EQ(j["field"], Json::parse(R"({"type": "affine", "c": 1, "g": [1, 0]})"));
  EXPECT_EQ(j["particles"]["offset"], Json::parse("[0.5, 0]"));
  EXPECT_EQ(j["outputs"], Json::parse(R"(["terms", "E_dx", "E_dl", "E_discr", "E_smooth"])"));
}

TEST(SceneJson, CanonicalJsonIsAFixedPoint) {
  const Json full = Json::parse(R"({
    "dimension": 2,
    "kernel": {"type": "wendland_c4", "R": 0.25},
    "wall": {"type": "plane"},
    "field": {"type": "quadratic", "c": 0.5, "g": [1.5, -2], "H": [[1, 0.25], [0.25, -3]]},
    "particles": {"R_over_dx": 6.5, "offset": [0.25, 0.125],
                  "disorder": {"sigma": 0.01, "relative_to": "dx", "seed": 18446744073709551615,
                               "realizations": 16}},
    "faces": {"R_over_dl": 3.5, "offset": 0.5, "points_per_face": 3},
    "operator": "difference",
    "probes": {"d_over_R": [0, 0.25, 1]},
    "origin_along_wall": 1000000.5,
    "outputs": ["E_dl", "E_smooth"]})");
  const Json once = canonical(full);
  EXPECT_EQ(once, full) << once.dump(2);
  EXPECT_EQ(canonical(once), once);
  EXPECT_EQ(once.dump(), canonical(once).dump());
}

/// One key set alone: it lands at its path in the canonical JSON, and survives a round trip.
struct KeyCase {
  std::string key;
  Json value;
};
void PrintTo(const KeyCase& c, std::ostream* os) {
  *os << c.key;
}

class SceneKeyRoundTrip : public ::testing::TestWithParam<KeyCase> {};

/// "particles.disorder.seed" -> the JSON pointer /particles/disorder/seed.
Json::json_pointer pointer_of(std::string key) {
  for (char& c : key) c = c == '.' ? '/' : c;
  return Json::json_pointer("/" + key);
}

TEST_P(SceneKeyRoundTrip, LandsAtItsPathAndRoundTrips) {
  const auto& [key, value] = GetParam();
  Json input = Json::object();
  input[pointer_of(key)] = value;
  const Json once = canonical(input);
  EXPECT_EQ(once.at(pointer_of(key)), value) << once.dump();
  EXPECT_EQ(canonical(once), once);
}

INSTANTIATE_TEST_SUITE_P(
    EveryKey, SceneKeyRoundTrip,
    ::testing::Values(
        KeyCase{"dimension", 2}, KeyCase{"kernel.type", "wendland_c2"},
        KeyCase{"kernel.type", "wendland_c4"}, KeyCase{"kernel.type", "wendland_c6"},
        KeyCase{"kernel.R", 2.5}, KeyCase{"wall.type", "plane"},
        KeyCase{"field", Json::parse(R"({"type": "affine", "c": 2, "g": [0.5, 0.25]})")},
        KeyCase{"field", Json::parse(R"({"type": "quadratic", "c": 0, "g": [0, 1],
                                         "H": [[2, 1], [1, 0]]})")},
        KeyCase{"field", Json::parse(R"({"type": "sine", "A": 2, "k": [3, 1], "p": 0.5})")},
        KeyCase{"field", Json::parse(R"({"type": "exponential", "A": 1.5, "k": [-4, 0]})")},
        KeyCase{"particles.R_over_dx", 7.25}, KeyCase{"particles.offset", Json::array({0, 0.5})},
        KeyCase{"particles.disorder.sigma", 0.05}, KeyCase{"particles.disorder.relative_to", "dx"},
        KeyCase{"particles.disorder.relative_to", "R"}, KeyCase{"particles.disorder.seed", 42u},
        KeyCase{"particles.disorder.realizations", 100}, KeyCase{"faces.R_over_dl", 1.25},
        KeyCase{"faces.offset", 0.5}, KeyCase{"faces.points_per_face", 2},
        KeyCase{"operator", "plain"}, KeyCase{"operator", "difference"},
        KeyCase{"operator", "symmetric"}, KeyCase{"probes.d_over_R", Json::array({0.5, 0, 0.75})},
        KeyCase{"origin_along_wall", -1e6}, KeyCase{"outputs", Json::array({"E_dx"})},
        KeyCase{"outputs", Json::array({"terms", "E_discr"})}));

TEST(SceneJson, FieldDefaultsWhenOnlyTheTypeIsGiven) {
  const Scene s = scene_from_json(Json::parse(R"({"field": {"type": "sine"}})"));
  const Field& field = std::get<Gradient>(s.quantity).field;
  ASSERT_TRUE(std::holds_alternative<SineField>(field));
  EXPECT_EQ(std::get<SineField>(field).A, SineField{}.A);
}

TEST(SceneJson, TwoDimensionalVectorsHaveZeroZ) {
  const Scene s = scene_from_json(Json::parse(R"({"field": {"g": [2, 3]}})"));
  const auto& g = std::get<AffineField>(std::get<Gradient>(s.quantity).field).g;
  EXPECT_EQ(g.z(), 0.0);
  EXPECT_EQ(g.y(), 3.0);
}

TEST(SceneJson, OutputsSelectTheFlags) {
  const Scene s = scene_from_json(Json::parse(R"({"outputs": ["E_dl"]})"));
  EXPECT_FALSE(s.outputs.terms);
  EXPECT_FALSE(s.outputs.E_dx);
  EXPECT_TRUE(s.outputs.E_dl);
  EXPECT_FALSE(s.outputs.needs_fluid_discrete());
}

TEST(SceneJson, LargeSeedIsExact) {
  const Scene s = scene_from_json(
      Json::parse(R"({"particles": {"disorder": {"seed": 12345678901234567890}}})"));
  EXPECT_EQ(s.particles.disorder.seed, 12345678901234567890ull);
}

/// A document and the key its error must name.
struct RefusalCase {
  std::string text;
  std::string key;
  std::string message;  ///< a part of the message
};
void PrintTo(const RefusalCase& c, std::ostream* os) {
  *os << c.text;
}

class SceneRefusal : public ::testing::TestWithParam<RefusalCase> {};

TEST_P(SceneRefusal, NamesTheKey) {
  const auto& c = GetParam();
  const auto e = error_of([&] { scene_from_json(Json::parse(c.text)); });
  EXPECT_EQ(e.key(), c.key) << e.what();
  EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
}

INSTANTIATE_TEST_SUITE_P(
    UnknownKeys, SceneRefusal,
    ::testing::Values(
        RefusalCase{R"({"colour": 1})", "colour", "unknown key"},
        RefusalCase{R"({"kernel": {"Rr": 1}})", "kernel.Rr", "unknown key"},
        RefusalCase{R"({"wall": {"shape": "plane"}})", "wall.shape", "unknown key"},
        RefusalCase{R"({"field": {"gg": [1, 0]}})", "field.gg", "unknown key"},
        RefusalCase{R"({"field": {"type": "sine", "g": [1, 0]}})", "field.g", "unknown key"},
        RefusalCase{R"({"particles": {"dx": 0.1}})", "particles.dx", "unknown key"},
        RefusalCase{R"({"particles": {"disorder": {"sigmaa": 0.1}}})", "particles.disorder.sigmaa",
                    "unknown key"},
        RefusalCase{R"({"faces": {"R_over_dx": 2}})", "faces.R_over_dx", "unknown key"},
        RefusalCase{R"({"probes": {"d": [0]}})", "probes.d", "unknown key"}));

INSTANTIATE_TEST_SUITE_P(
    WrongTypes, SceneRefusal,
    ::testing::Values(
        RefusalCase{R"([1, 2])", "", "expected an object"},
        RefusalCase{R"({"particles": {"R_over_dx": "4"}})", "particles.R_over_dx",
                    "expected a number"},
        RefusalCase{R"({"particles": {"R_over_dx": null}})", "particles.R_over_dx",
                    "expected a number"},
        RefusalCase{R"({"kernel": 3})", "kernel", "expected an object"},
        RefusalCase{R"({"dimension": 2.5})", "dimension", "expected an integer"},
        RefusalCase{R"({"dimension": 4})", "dimension", "must be in [2, 3]"},
        RefusalCase{R"({"field": {"g": [1, 0, 0]}})", "field.g", "expected 2 numbers"},
        RefusalCase{R"({"field": {"g": [1, "0"]}})", "field.g[1]", "expected a number"},
        RefusalCase{R"({"field": {"type": "quadratic", "H": [[1, 2], [3, 4]]}})", "field.H",
                    "symmetric"},
        RefusalCase{R"({"field": {"type": "cubic"}})", "field.type", "unknown value"},
        RefusalCase{R"({"particles": {"offset": [0.5]}})", "particles.offset",
                    "expected 2 numbers"},
        RefusalCase{R"({"particles": {"disorder": {"seed": -1}}})", "particles.disorder.seed",
                    "non-negative integer"},
        RefusalCase{R"({"particles": {"disorder": {"seed": 1.5}}})", "particles.disorder.seed",
                    "non-negative integer"},
        RefusalCase{R"({"particles": {"disorder": {"relative_to": "h"}}})",
                    "particles.disorder.relative_to", "unknown value"},
        RefusalCase{R"({"particles": {"disorder": {"realizations": 0}}})",
                    "particles.disorder.realizations", "must be in"},
        RefusalCase{R"({"faces": {"points_per_face": 1.5}})", "faces.points_per_face",
                    "expected an integer"},
        RefusalCase{R"({"kernel": {"type": "gauss"}})", "kernel.type", "unknown value"},
        RefusalCase{R"({"wall": {"type": "circle"}})", "wall.type", "unknown value"},
        RefusalCase{R"({"operator": "fancy"})", "operator", "unknown value"},
        RefusalCase{R"({"operator": 1})", "operator", "expected a string"},
        RefusalCase{R"({"probes": {"d_over_R": 0.5}})", "probes.d_over_R", "expected an array"},
        RefusalCase{R"({"probes": {"d_over_R": []}})", "probes.d_over_R", "at least one"},
        RefusalCase{R"({"outputs": ["E_dx", "E_dy"]})", "outputs[1]", "unknown output"},
        RefusalCase{R"({"outputs": ["E_dx", "E_dx"]})", "outputs[1]", "twice"},
        RefusalCase{R"({"outputs": []})", "outputs", "at least one"},
        RefusalCase{R"({"origin_along_wall": true})", "origin_along_wall", "expected a number"}));

TEST(SceneJson, NonFiniteNumbersBuiltInCodeAreRefused) {
  Json j = Json::object();
  j["kernel"]["R"] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(error_of([&] { scene_from_json(j); }).key(), "kernel.R");
  j = Json::object();
  j["probes"]["d_over_R"] = {0.0, std::numeric_limits<double>::infinity()};
  EXPECT_EQ(error_of([&] { scene_from_json(j); }).key(), "probes.d_over_R[1]");
}

// The value checks below are the engine's (sphbim::validate), reported under the same key.

TEST(SceneJsonValidate, ZeroOrNegativeSpacingIsRefused) {
  auto e = error_of([] { scene_from_json(Json::parse(R"({"particles": {"R_over_dx": 0}})")); });
  EXPECT_EQ(e.key(), "particles.R_over_dx") << e.what();
  e = error_of([] { scene_from_json(Json::parse(R"({"faces": {"R_over_dl": -2}})")); });
  EXPECT_EQ(e.key(), "faces.R_over_dl") << e.what();
  e = error_of([] { scene_from_json(Json::parse(R"({"kernel": {"R": 0}})")); });
  EXPECT_EQ(e.key(), "kernel.R") << e.what();
}

TEST(SceneJsonValidate, KernelRadiusAndTermsStayRepresentable) {
  // Every length is computed in units of R and every term is |phi| / R: R and 1/R must be
  // doubles, and so must the terms.
  for (const char* text : {R"({"kernel": {"R": 1e-301}})", R"({"kernel": {"R": 1e301}})",
                           R"({"kernel": {"R": 1e-200}, "field": {"c": 1e101, "g": [0, 0]}})"}) {
    const auto e = error_of([&] { scene_from_json(Json::parse(text)); });
    EXPECT_EQ(e.key(), "kernel.R") << text << ": " << e.what();
    EXPECT_NE(std::string(e.what()).find("1e300"), std::string::npos) << e.what();
  }
  for (const char* text : {R"({"kernel": {"R": 1e-300}, "field": {"c": 0.5, "g": [0, 0]}})",
                           R"({"kernel": {"R": 1e300}, "field": {"c": 1, "g": [0, 0]}})",
                           R"({"kernel": {"R": 1e-150}, "field": {"c": 1e100, "g": [0, 0]}})"}) {
    EXPECT_NO_THROW(scene_from_json(Json::parse(text))) << text;
  }
}

TEST(SceneJsonValidate, ProbeOutsideTheSupportIsRefused) {
  const auto e =
      error_of([] { scene_from_json(Json::parse(R"({"probes": {"d_over_R": [0, 1.5]}})")); });
  EXPECT_EQ(e.key().rfind("probes.d_over_R", 0), 0u) << e.what();
}

TEST(SceneJsonValidate, ThreeDimensionsTakeThreeComponentsAndDisorder) {
  const Scene s = scene_from_json(Json::parse(R"({"dimension": 3})"));
  EXPECT_EQ(scene_to_json(s).at("particles").at("offset").size(), 3u);
  const Scene disordered = scene_from_json(
      Json::parse(R"({"dimension": 3, "particles": {"disorder": {"sigma": 0.01}}})"));
  EXPECT_EQ(disordered.particles.disorder.sigma, 0.01);
  const auto disorder = error_of([] {
    scene_from_json(Json::parse(R"({"dimension": 3, "particles": {"disorder": {"sigma": 2}}})"));
  });
  EXPECT_EQ(disorder.key(), "particles.disorder.sigma") << disorder.what();  // above R
  const auto dimension = error_of([] { scene_from_json(Json::parse(R"({"dimension": 4})")); });
  EXPECT_EQ(dimension.key(), "dimension") << dimension.what();
}

TEST(SceneJsonValidate, ParticleCapIsEnforced) {
  Limits limits;
  limits.max_particles = 100;
  const auto e = error_of(
      [&] { scene_from_json(Json::parse(R"({"particles": {"R_over_dx": 64}})"), limits); });
  EXPECT_EQ(e.key().rfind("particles", 0), 0u) << e.what();
}

// ---- polygon walls, point probes, a direction, the divergence ------------------------------

// The canonical texts of scenes without the new keys, as the codec wrote them before the keys
// existed: the point hashes of stored sweeps depend on them byte for byte.
constexpr const char* kDefaultSceneText =
    R"({"dimension":2,"faces":{"R_over_dl":4.0,"offset":0.0,"points_per_face":1},)"
    R"("field":{"c":1.0,"g":[1.0,0.0],"type":"affine"},"kernel":{"R":1.0,"type":"wendland_c2"},)"
    R"("operator":"plain","origin_along_wall":0.0,)"
    R"("outputs":["terms","E_dx","E_dl","E_discr","E_smooth"],)"
    R"("particles":{"R_over_dx":4.0,"disorder":{"realizations":1,"relative_to":"R","seed":1,)"
    R"("sigma":0.0},"offset":[0.5,0.0]},"probes":{"d_over_R":[0.0]},"wall":{"type":"plane"}})";
constexpr const char* kPlaneSceneText =
    R"({"dimension":2,"faces":{"R_over_dl":3.5,"offset":0.5,"points_per_face":3},)"
    R"("field":{"A":0.5,"k":[1.5,-2.0],"p":0.25,"type":"sine"},)"
    R"("kernel":{"R":0.25,"type":"wendland_c4"},"operator":"difference",)"
    R"("origin_along_wall":1000000.5,"outputs":["E_dl","E_smooth"],)"
    R"("particles":{"R_over_dx":6.5,"disorder":{"realizations":16,"relative_to":"dx","seed":7,)"
    R"("sigma":0.01},"offset":[0.25,0.125]},"probes":{"d_over_R":[0.0,0.25,1.0]},)"
    R"("wall":{"type":"plane"}})";
constexpr const char* k3dSceneText =
    R"({"dimension":3,"faces":{"R_over_dl":4.0,"offset":0.0,"points_per_face":1},)"
    R"("field":{"c":1.0,"g":[1.0,0.0,0.0],"type":"affine"},)"
    R"("kernel":{"R":1.0,"type":"wendland_c2"},"operator":"plain","origin_along_wall":0.0,)"
    R"("outputs":["terms","E_dx","E_dl","E_discr","E_smooth"],)"
    R"("particles":{"R_over_dx":4.0,"disorder":{"realizations":1,"relative_to":"R","seed":1,)"
    R"("sigma":0.0},"offset":[0.5,0.0,0.0]},"probes":{"d_over_R":[0.0]},"wall":{"type":"plane"}})";

TEST(SceneJsonText, ScenesWithoutTheNewKeysKeepTheirCanonicalText) {
  EXPECT_EQ(scene_to_json(Scene{}).dump(), kDefaultSceneText);
  for (const char* text : {kDefaultSceneText, kPlaneSceneText, k3dSceneText}) {
    EXPECT_EQ(canonical(Json::parse(text)).dump(), text);
  }
}

/// A fluid quadrant x > 0, y > 0: down the y axis, then along the x axis (fluid on the left).
constexpr const char* kOpenWall =
    R"("wall": {"type": "polygon", "vertices": [[0, 2], [0, 0], [2, 0]]})";
/// The square [0, 2]^2, counter-clockwise: the fluid inside.
constexpr const char* kSquareInside =
    R"("wall": {"type": "polygon", "vertices": [[0, 0], [2, 0], [2, 2], [0, 2]], "closed": true,
                "fluid": "inside"})";
/// The same square clockwise: the fluid outside.
constexpr const char* kSquareOutside =
    R"("wall": {"type": "polygon", "vertices": [[0, 0], [0, 2], [2, 2], [2, 0]], "closed": true,
                "fluid": "outside"})";

/// The cube [0, 2]^3 as a mesh wall (counter-clockwise seen from outside), the fluid inside.
constexpr const char* kCubeInside =
    R"("dimension": 3,
       "wall": {"type": "mesh", "fluid": "inside",
                "vertices": [[0, 0, 0], [2, 0, 0], [2, 2, 0], [0, 2, 0],
                             [0, 0, 2], [2, 0, 2], [2, 2, 2], [0, 2, 2]],
                "triangles": [[0, 2, 1], [0, 3, 2], [4, 5, 6], [4, 6, 7], [0, 1, 5], [0, 5, 4],
                              [1, 2, 6], [1, 6, 5], [2, 3, 7], [2, 7, 6], [3, 0, 4], [3, 4, 7]]})";

Json scene_text(const std::string& members) {
  return Json::parse("{" + members + "}");
}

/// A scene given by its members and the canonical JSON it must have.
struct TextCase {
  std::string members;
  std::string canonical_parts;  ///< members the canonical JSON must hold exactly
};
void PrintTo(const TextCase& c, std::ostream* os) {
  *os << c.members;
}

class GeneralSceneRoundTrip : public ::testing::TestWithParam<TextCase> {};

TEST_P(GeneralSceneRoundTrip, CanonicalJsonHoldsTheKeysAndIsAFixedPoint) {
  const Json once = canonical(scene_text(GetParam().members));
  const Json parts = scene_text(GetParam().canonical_parts);
  for (const auto& [key, value] : parts.items()) {
    EXPECT_EQ(once.at(key), value) << key << " in " << once.dump();
  }
  EXPECT_EQ(canonical(once), once);
  EXPECT_EQ(canonical(once).dump(), once.dump());
}

INSTANTIATE_TEST_SUITE_P(
    NewKeys, GeneralSceneRoundTrip,
    ::testing::Values(
        TextCase{std::string(kOpenWall) + R"(, "probes": {"points": [[0.5, 0.5], [1, 0.25]]})",
                 R"("wall": {"type": "polygon", "vertices": [[0, 2], [0, 0], [2, 0]],
                             "closed": false},
                    "probes": {"points": [[0.5, 0.5], [1, 0.25]]})"},
        TextCase{std::string(kSquareInside) + R"(, "probes": {"points": [[1, 1]]})",
                 R"("wall": {"type": "polygon", "vertices": [[0, 0], [2, 0], [2, 2], [0, 2]],
                             "closed": true, "fluid": "inside"})"},
        TextCase{std::string(kSquareOutside) + R"(, "probes": {"points": [[3, 1]]})",
                 R"("wall": {"type": "polygon", "vertices": [[0, 0], [0, 2], [2, 2], [2, 0]],
                             "closed": true, "fluid": "outside"})"},
        // "closed": true without "fluid": inside, written out.
        TextCase{R"("wall": {"type": "polygon", "vertices": [[0, 0], [2, 0], [2, 2], [0, 2]],
                             "closed": true}, "probes": {"points": [[1, 1]]})",
                 R"("wall": {"type": "polygon", "vertices": [[0, 0], [2, 0], [2, 2], [0, 2]],
                             "closed": true, "fluid": "inside"})"},
        TextCase{R"("probes": {"points": [[0.5, -3], [0, 7]]})",
                 R"("wall": {"type": "plane"}, "probes": {"points": [[0.5, -3], [0, 7]]})"},
        TextCase{R"("probes": {"d_over_R": [0.5], "direction": [0, -1]})",
                 R"("probes": {"d_over_R": [0.5], "direction": [0, -1]})"},
        TextCase{R"("probes": {"points": [[0.25, 0]], "direction": [0.6, 0.8]})",
                 R"("probes": {"points": [[0.25, 0]], "direction": [0.6, 0.8]})"},
        // The order of the keys does not matter: the quantity decides how the field reads.
        TextCase{R"("field": {"type": "vector", "x": {"type": "sine", "A": 2, "k": [1, 0.5]},
                              "y": {"c": 0.5, "g": [0, 2]}},
                    "quantity": "divergence", "probes": {"d_over_R": [0.25]})",
                 R"("quantity": "divergence",
                    "field": {"type": "vector",
                              "x": {"type": "sine", "A": 2, "k": [1, 0.5], "p": 0},
                              "y": {"type": "affine", "c": 0.5, "g": [0, 2]}})"},
        TextCase{R"("quantity": "divergence", "field": {"type": "vector"})",
                 R"("quantity": "divergence",
                    "field": {"type": "vector", "x": {"type": "affine", "c": 1, "g": [1, 0]},
                              "y": {"type": "affine", "c": 0, "g": [0, 1]}})"},
        TextCase{R"("quantity": "gradient")", R"("probes": {"d_over_R": [0]})"},
        // In 3D the vector field has a z component, written back with its default.
        TextCase{R"("dimension": 3, "quantity": "divergence",
                    "field": {"type": "vector", "z": {"type": "sine", "k": [0, 1, 2]}})",
                 R"("quantity": "divergence",
                    "field": {"type": "vector", "x": {"type": "affine", "c": 1, "g": [1, 0, 0]},
                              "y": {"type": "affine", "c": 0, "g": [0, 1, 0]},
                              "z": {"type": "sine", "A": 1, "k": [0, 1, 2], "p": 0}})"},
        TextCase{R"("dimension": 3, "probes": {"d_over_R": [0.5], "direction": [0, 0.6, -0.8]})",
                 R"("probes": {"d_over_R": [0.5], "direction": [0, 0.6, -0.8]})"},
        // A mesh wall keeps its vertices, triangles and side; its probes have three components.
        TextCase{std::string(kCubeInside) + R"(, "probes": {"points": [[1, 1, 0.5]]})",
                 std::string(kCubeInside) + R"(, "probes": {"points": [[1, 1, 0.5]]})"},
        TextCase{std::string(kCubeInside) +
                     R"(, "probes": {"segment": {"from": [0, 1, 1], "to": [1, 1, 1],
                                                 "count": 3}})",
                 R"("probes": {"points": [[0, 1, 1], [0.5, 1, 1], [1, 1, 1]]})"}));

TEST(SceneJsonGeneral, DefaultsOfTheNewKeysAreLeftOutOfTheText) {
  const Json j = canonical(scene_text(R"("quantity": "gradient",
                                         "probes": {"d_over_R": [0], "direction": [1, 0]})"));
  EXPECT_EQ(j.dump(), kDefaultSceneText);
}

TEST(SceneJsonGeneral, ValuesReachTheScene) {
  const Scene s = scene_from_json(
      scene_text(std::string(kSquareOutside) +
                 R"(, "probes": {"points": [[3, 1], [-0.5, 0.25]], "direction": [0, 1]})"));
  const auto* polygon = std::get_if<PolygonSpec>(&s.wall);
  ASSERT_NE(polygon, nullptr);
  ASSERT_EQ(polygon->vertices.size(), 4u);
  EXPECT_EQ(polygon->vertices[1], Vec2(0.0, 2.0));
  EXPECT_TRUE(polygon->closed);
  EXPECT_EQ(polygon->fluid, FluidSide::outside);
  const auto* probes = std::get_if<PointProbes>(&s.probes);
  ASSERT_NE(probes, nullptr);
  ASSERT_EQ(probes->points.size(), 2u);
  EXPECT_EQ(probes->points[1], Vec3(-0.5, 0.25, 0.0));
  const auto* gradient = std::get_if<Gradient>(&s.quantity);
  ASSERT_NE(gradient, nullptr);
  EXPECT_EQ(gradient->direction, Vec3(0.0, 1.0, 0.0));

  const Scene d = scene_from_json(scene_text(
      R"("quantity": "divergence", "field": {"type": "vector", "y": {"type": "exponential"}})"));
  const auto* divergence = std::get_if<Divergence>(&d.quantity);
  ASSERT_NE(divergence, nullptr);
  EXPECT_TRUE(std::holds_alternative<AffineField>(divergence->field.x));
  EXPECT_TRUE(std::holds_alternative<ExponentialField>(divergence->field.y));
}

/// The scene's point probes (none when its probes lie on the plane's normal line).
std::vector<Vec3> probe_points_of(const Scene& s) {
  const auto* probes = std::get_if<PointProbes>(&s.probes);
  return probes == nullptr ? std::vector<Vec3>{} : probes->points;
}

TEST(SceneJsonGeneral, DirectionHasThreeComponentsIn3d) {
  const Scene s = scene_from_json(
      scene_text(R"("dimension": 3, "probes": {"d_over_R": [0.5], "direction": [0, 0, -1]})"));
  EXPECT_EQ(std::get<Gradient>(s.quantity).direction, Vec3(0.0, 0.0, -1.0));
  EXPECT_EQ(scene_to_json(s)["probes"]["direction"], Json::parse("[0, 0, -1]"));
  // The default (the plane's normal e_x) stays out of the 3D text too.
  const Json j = canonical(scene_text(R"("dimension": 3, "probes": {"direction": [1, 0, 0]})"));
  EXPECT_EQ(j.dump(), k3dSceneText);
}

TEST(SceneJsonGeneral, SegmentExpandsIntoEvenlySpacedPointsWithBothEnds) {
  const Scene s = scene_from_json(
      scene_text(R"("probes": {"segment": {"from": [0.25, -1], "to": [0.25, 1], "count": 5}})"));
  const std::vector<Vec3> expected = {Vec3(0.25, -1.0, 0.0), Vec3(0.25, -0.5, 0.0),
                                      Vec3(0.25, 0.0, 0.0), Vec3(0.25, 0.5, 0.0),
                                      Vec3(0.25, 1.0, 0.0)};
  EXPECT_EQ(probe_points_of(s), expected);  // dyadic values: every point is exact
  const Json j = scene_to_json(s);
  EXPECT_FALSE(j["probes"].contains("segment"));  // canonical: written as its points
  EXPECT_EQ(j["probes"]["points"],
            Json::parse("[[0.25, -1], [0.25, -0.5], [0.25, 0], [0.25, 0.5], [0.25, 1]]"));
  EXPECT_EQ(canonical(j), j);
}

TEST(SceneJsonGeneral, SegmentEndsAreExactAndInnerPointsEven) {
  const Scene s = scene_from_json(
      scene_text(R"("probes": {"segment": {"from": [0.1, 0.3], "to": [0.7, -0.2], "count": 7}})"));
  const std::vector<Vec3> points = probe_points_of(s);
  ASSERT_EQ(points.size(), 7u);
  // The ends are the given numbers themselves, not from + (to - from) rounded.
  EXPECT_EQ(points.front(), Vec3(0.1, 0.3, 0.0));
  EXPECT_EQ(points.back(), Vec3(0.7, -0.2, 0.0));
  for (std::size_t i = 0; i < 7; ++i) {
    const double t = static_cast<double>(i) / 6.0;
    EXPECT_TRUE(test::near(points[i].x(), 0.1 + t * 0.6, test::kFewUlps, test::kFewUlps));
    EXPECT_TRUE(test::near(points[i].y(), 0.3 - t * 0.5, test::kFewUlps, test::kFewUlps));
    EXPECT_EQ(points[i].z(), 0.0);
  }
}

TEST(SceneJsonGeneral, SegmentOfOnePointIsItsStart) {
  const Scene s = scene_from_json(
      scene_text(R"("probes": {"segment": {"from": [0.5, 2], "to": [9, 9], "count": 1}})"));
  EXPECT_EQ(probe_points_of(s), std::vector<Vec3>{Vec3(0.5, 2.0, 0.0)});
}

INSTANTIATE_TEST_SUITE_P(
    GeneralKeys, SceneRefusal,
    ::testing::Values(
        // Unknown keys, at every level.
        RefusalCase{R"({"wall": {"type": "polygon", "vertices": [[0, 1], [0, -1]], "side": 1}})",
                    "wall.side", "unknown key"},
        RefusalCase{R"({"probes": {"points": [[0.5, 0]], "dir": [1, 0]}})", "probes.dir",
                    "unknown key"},
        RefusalCase{R"({"probes": {"segment": {"from": [0.5, 0], "to": [0.5, 1], "count": 2,
                                                "step": 1}}})",
                    "probes.segment.step", "unknown key"},
        RefusalCase{R"({"quantity": "divergence", "field": {"type": "vector", "z": {}}})",
                    "field.z", "unknown key"},
        RefusalCase{R"({"quantity": "divergence", "field": {"type": "vector", "x": {"cc": 1}}})",
                    "field.x.cc", "unknown key"},
        // The wall.
        RefusalCase{R"({"wall": {"type": "polygon"}})", "wall.vertices", "needs"},
        RefusalCase{R"({"wall": {"type": "plane", "vertices": [[0, 1], [0, -1]]}})",
                    "wall.vertices", "\"polygon\" or \"mesh\" only"},
        RefusalCase{R"({"wall": {"closed": true}})", "wall.closed", "\"polygon\" only"},
        RefusalCase{R"({"wall": {"fluid": "inside"}})", "wall.fluid",
                    "\"polygon\" or \"mesh\" only"},
        RefusalCase{R"({"wall": {"triangles": [[0, 1, 2]]}})", "wall.triangles", "\"mesh\" only"},
        RefusalCase{R"({"wall": {"type": "polygon", "vertices": [[0, 1], [0, -1]],
                                 "fluid": "inside"}})",
                    "wall.fluid", "closed wall only"},
        RefusalCase{R"({"wall": {"type": "polygon", "vertices": [[0, 1], [0, -1]],
                                 "closed": false, "fluid": "outside"}})",
                    "wall.fluid", "closed wall only"},
        RefusalCase{R"({"wall": {"type": "polygon", "vertices": [[0, 0], [1, 0], [1, 1]],
                                 "closed": true, "fluid": "left"}})",
                    "wall.fluid", "unknown value"},
        RefusalCase{R"({"wall": {"type": "polygon", "vertices": [[0, 1], [0, -1]],
                                 "closed": 1}})",
                    "wall.closed", "true or false"},
        RefusalCase{R"({"wall": {"type": "polygon", "vertices": [[0, 1], [0, -1, 2]]}})",
                    "wall.vertices[1]", "expected 2 numbers"},
        RefusalCase{R"({"wall": {"type": "polygon", "vertices": [[0, 1], 5]}})", "wall.vertices[1]",
                    "expected an array"},
        RefusalCase{R"({"wall": {"type": "polygon", "vertices": [[0, 1], [0, "-1"]]}})",
                    "wall.vertices[1][1]", "expected a number"},
        RefusalCase{R"({"wall": {"type": "polygon", "vertices": {"a": 1}}})", "wall.vertices",
                    "expected an array"},
        RefusalCase{R"({"wall": {"type": 2}})", "wall.type", "expected a string"},
        RefusalCase{R"({"wall": "polygon"})", "wall", "expected an object"},
        // The quantity and the field.
        RefusalCase{R"({"quantity": "curl"})", "quantity", "unknown value"},
        RefusalCase{R"({"field": {"type": "vector", "x": {"c": 1}}})", "field.type",
                    "needs \"quantity\": \"divergence\""},
        RefusalCase{R"({"quantity": "divergence", "field": {"type": "affine", "c": 1}})",
                    "field.type", "takes a vector field"},
        RefusalCase{R"({"quantity": "divergence", "field": {"c": 1}})", "field",
                    "takes a vector field"},
        RefusalCase{R"({"quantity": "divergence", "field": {"type": 3}})", "field.type",
                    "expected a string"},
        RefusalCase{R"({"quantity": "divergence", "field": {"type": "vector",
                                                             "x": {"type": "vector"}}})",
                    "field.x.type", "unknown value"},
        RefusalCase{R"({"quantity": "divergence", "field": {"type": "vector", "y": {"g": [1]}}})",
                    "field.y.g", "expected 2 numbers"},
        // The probes.
        RefusalCase{R"({"probes": {"d_over_R": [0], "points": [[0.5, 0]]}})", "probes.points",
                    "one of d_over_R, points and segment"},
        RefusalCase{R"({"probes": {"points": [[0.5, 0]], "segment": {}}})", "probes.segment",
                    "points is given too"},
        RefusalCase{R"({"probes": {"segment": {"from": [0.5, 0], "to": [0.5, 1], "count": 2},
                                   "d_over_R": [0]}})",
                    "probes.segment", "d_over_R is given too"},
        RefusalCase{R"({"probes": {"points": []}})", "probes.points", "at least one"},
        RefusalCase{R"({"probes": {"points": [[0.5, 0], [0.5]]}})", "probes.points[1]",
                    "expected 2 numbers"},
        RefusalCase{R"({"probes": {"points": [[0.5, 0], [0.5, null]]}})", "probes.points[1][1]",
                    "expected a number"},
        RefusalCase{R"({"probes": {"points": [0.5, 0]}})", "probes.points[0]", "expected an array"},
        RefusalCase{R"({"probes": {"segment": {"from": [0.5, 0], "to": [0.5, 1]}}})",
                    "probes.segment.count", "needs from, to and count"},
        RefusalCase{R"({"probes": {"segment": {"to": [0.5, 1], "count": 3}}})",
                    "probes.segment.from", "needs from, to and count"},
        RefusalCase{R"({"probes": {"segment": {"from": [0.5, 0], "to": [0.5, 1], "count": 0}}})",
                    "probes.segment.count", "must be in [1, 1000000]"},
        RefusalCase{R"({"probes": {"segment": {"from": [0.5, 0], "to": [0.5, 1],
                                               "count": 2.5}}})",
                    "probes.segment.count", "expected an integer"},
        RefusalCase{R"({"probes": {"segment": {"from": [0.5, 0], "to": [0.5, 1],
                                               "count": 1e12}}})",
                    "probes.segment.count", "must be in"},
        RefusalCase{R"({"probes": {"segment": {"from": [0.5, 0, 0], "to": [0.5, 1],
                                               "count": 2}}})",
                    "probes.segment.from", "expected 2 numbers"},
        RefusalCase{R"({"probes": {"direction": [1]}})", "probes.direction", "expected 2 numbers"},
        RefusalCase{R"({"probes": {"direction": "x"}})", "probes.direction", "expected an array"},
        // Points have the scene's dimension, and lie in the fluid or on the wall.
        RefusalCase{R"({"dimension": 3, "probes": {"points": [[0.5, 0]]}})", "probes.points[0]",
                    "expected 3 numbers"},
        RefusalCase{R"({"dimension": 3, "probes": {"points": [[0.5, 0, 0], [-0.5, 0, 0]]}})",
                    "probes.points[1]", "outside the fluid"},
        RefusalCase{R"({"probes": {"segment": {"from": [0.5, 0, 0], "to": [-0.5, 1, 0],
                                               "count": 3}}, "dimension": 3})",
                    "probes.segment", "probe 2 of the segment lies outside the fluid"},
        // The direction has the scene's dimension: three components in 3D.
        RefusalCase{R"({"dimension": 3, "probes": {"direction": [1, 0]}})", "probes.direction",
                    "expected 3 numbers"},
        RefusalCase{R"({"probes": {"direction": [0, 0, 1]}})", "probes.direction",
                    "expected 2 numbers"},
        // The divergence is a scalar: it has no direction to project on.
        RefusalCase{R"({"quantity": "divergence", "probes": {"direction": [0, 1]}})",
                    "probes.direction", "applies to the gradient only"},
        RefusalCase{R"({"probes": {"direction": [1, 0]}, "quantity": "divergence"})",
                    "probes.direction", "applies to the gradient only"}));

// The value checks of the general path are the engine's, under the JSON keys.
INSTANTIATE_TEST_SUITE_P(
    GeneralValues, SceneRefusal,
    ::testing::Values(
        RefusalCase{R"({"probes": {"d_over_R": [0.5], "direction": [2, 0]}})", "probes.direction",
                    "unit"},
        RefusalCase{
            std::string("{") + kSquareInside + R"(, "probes": {"points": [[1, 1], [3, 1]]}})",
            "probes.points[1]", "outside the fluid"},
        RefusalCase{std::string("{") + kSquareOutside + R"(, "probes": {"points": [[1, 1]]}})",
                    "probes.points[0]", "outside the fluid"},
        // A segment's probes are named by the segment, with the probe's index.
        RefusalCase{std::string("{") + kOpenWall +
                        R"(, "probes": {"segment": {"from": [1, 1], "to": [-1, 1], "count": 3}}})",
                    "probes.segment", "probe 2 of the segment lies outside the fluid"},
        RefusalCase{std::string("{") + kSquareInside + R"(})", "probes", "probes.points"},
        RefusalCase{R"({"wall": {"type": "polygon", "vertices": [[0, 0], [1, 0], [1, 1]],
                                 "closed": true, "fluid": "outside"},
                        "probes": {"points": [[5, 5]]}})",
                    "wall.fluid", "counter-clockwise"},
        RefusalCase{R"({"wall": {"type": "polygon", "vertices": [[0, 1]]},
                        "probes": {"points": [[5, 5]]}})",
                    "wall.vertices", "at least 2"},
        RefusalCase{R"({"wall": {"type": "polygon", "vertices": [[0, 1], [0, 1]]},
                        "probes": {"points": [[5, 5]]}})",
                    "wall.vertices[1]", "zero-length"},
        RefusalCase{
            R"({"dimension": 3, "wall": {"type": "polygon", "vertices": [[0, 1], [0, -1]]}})",
            "wall.type", "2D only"},
        RefusalCase{R"({"dimension": 3, "quantity": "divergence",
                        "field": {"type": "vector", "z": {"type": "sine", "k": [0, 0, 2000]}}})",
                    "field.z.k", "oscillations"},
        RefusalCase{R"({"dimension": 3, "quantity": "divergence",
                        "field": {"type": "vector", "z": {"g": [0, 1]}}})",
                    "field.z.g", "expected 3 numbers"},
        RefusalCase{R"({"quantity": "divergence",
                        "field": {"type": "vector", "y": {"type": "sine", "k": [2000, 0]}}})",
                    "field.y.k", "oscillations"},
        RefusalCase{R"({"quantity": "divergence",
                        "field": {"type": "vector", "x": {"type": "exponential", "k": [900, 0]}}})",
                    "field.x", "overflow"},
        RefusalCase{R"({"dimension": 3, "probes": {"direction": [0, 0.6, 0.6]}})",
                    "probes.direction", "unit"},
        // Mesh walls: the JSON's shape here, the mesh's defects by the engine, with the index.
        RefusalCase{R"({"dimension": 3, "wall": {"type": "mesh", "vertices": [[0, 0, 0]]}})",
                    "wall.triangles", "needs vertices and triangles"},
        RefusalCase{R"({"dimension": 3, "wall": {"type": "mesh", "triangles": [[0, 1, 2]]}})",
                    "wall.vertices", "needs vertices and triangles"},
        RefusalCase{R"({"dimension": 3, "wall": {"type": "mesh", "vertices": [[0, 0]],
                                                 "triangles": []}})",
                    "wall.vertices[0]", "expected 3 numbers"},
        RefusalCase{R"({"dimension": 3, "wall": {"type": "mesh", "vertices": [],
                                                 "triangles": [[0, 1]]}})",
                    "wall.triangles[0]", "expected 3 vertex indices"},
        RefusalCase{R"({"dimension": 3, "wall": {"type": "mesh", "vertices": [],
                                                 "triangles": [[0, -1, 2]]}})",
                    "wall.triangles[0][1]", ""},
        RefusalCase{R"({"dimension": 3, "wall": {"type": "mesh", "vertices": [],
                                                 "triangles": [], "closed": true}})",
                    "wall.closed", "unknown key"},
        RefusalCase{std::string("{") + kCubeInside + R"(, "probes": {"points": [[3, 1, 1]]}})",
                    "probes.points[0]", "outside the fluid"},
        RefusalCase{std::string("{") + kCubeInside + R"(, "probes": {"d_over_R": [0.5]}})",
                    "probes", "probes.points"},
        RefusalCase{R"({"wall": {"type": "mesh", "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0],
                                                              [0, 0, 1]],
                                 "triangles": [[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]]},
                        "probes": {"points": [[0.1, 0.1]]}})",
                    "wall.type", "3D"},
        RefusalCase{R"({"dimension": 3,
                        "wall": {"type": "mesh", "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0],
                                                              [0, 0, 1]],
                                 "triangles": [[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 3]]},
                        "probes": {"points": [[0.1, 0.1, 0.1]]}})",
                    "wall.triangles[3]", "degenerate"},
        RefusalCase{R"({"dimension": 3,
                        "wall": {"type": "mesh", "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0],
                                                              [0, 0, 1]],
                                 "triangles": [[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 2, 3]]},
                        "probes": {"points": [[0.1, 0.1, 0.1]]}})",
                    "wall.triangles[3]", "orientations disagree"}));

TEST(SceneJsonGeneral, SelfIntersectingWallIsRefusedUnderWall) {
  // A bow tie: the first and the last segment cross.
  const auto e = error_of([] {
    scene_from_json(Json::parse(R"({"wall": {"type": "polygon",
                                             "vertices": [[0, 0], [2, 2], [2, 0], [0, 2]]},
                                    "probes": {"points": [[1, 1.5]]}})"));
  });
  EXPECT_EQ(e.key().rfind("wall", 0), 0u) << e.key() << ": " << e.what();
  EXPECT_NE(std::string(e.what()).find("intersects itself"), std::string::npos) << e.what();
}

TEST(SceneJsonGeneral, NonFiniteNumbersBuiltInCodeAreRefused) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  constexpr double inf = std::numeric_limits<double>::infinity();
  Json j = scene_text(kOpenWall);
  j["wall"]["vertices"][1][0] = nan;
  EXPECT_EQ(error_of([&] { scene_from_json(j); }).key(), "wall.vertices[1][0]");
  j = scene_text(R"("probes": {"points": [[0.5, 0], [0.5, 1]]})");
  j["probes"]["points"][1][1] = -inf;
  EXPECT_EQ(error_of([&] { scene_from_json(j); }).key(), "probes.points[1][1]");
  j = scene_text(R"("probes": {"segment": {"from": [0.5, 0], "to": [0.5, 1], "count": 2}})");
  j["probes"]["segment"]["to"][0] = nan;
  EXPECT_EQ(error_of([&] { scene_from_json(j); }).key(), "probes.segment.to[0]");
  j = scene_text(R"("probes": {"direction": [1, 0]})");
  j["probes"]["direction"][0] = inf;
  EXPECT_EQ(error_of([&] { scene_from_json(j); }).key(), "probes.direction[0]");
  j = scene_text(R"("quantity": "divergence", "field": {"type": "vector", "y": {"c": 0}})");
  j["field"]["y"]["c"] = nan;
  EXPECT_EQ(error_of([&] { scene_from_json(j); }).key(), "field.y.c");
}

// ---- result_to_json ------------------------------------------------------------------------

SceneResult sample_result() {
  ProbeResult p;
  p.d_over_R = 0.25;
  p.gamma = 0.8;
  p.exact_gradient = 1.0;
  p.fluid = {0.9, 0.91, 1e-15};
  p.boundary = {0.1, std::nullopt, 0.0};
  p.E_dx = ErrorValue{1e-3, std::nullopt};
  ErrorStats stats;
  stats.mean = 0.5;
  stats.std = 0.1;
  stats.rms = 0.51;
  stats.min = 0.2;
  stats.max = 0.8;
  stats.standard_error = 0.01;
  stats.count = 100;
  stats.undefined = 2;
  p.E_dl = ErrorValue{std::nullopt, stats};
  // E_discr: asked for, but neither value nor stats (undefined); E_smooth: zero.
  p.E_discr = ErrorValue{};
  p.E_smooth = ErrorValue{0.0, std::nullopt};
  p.cost.particles = 50;
  p.cost.faces = 4;
  p.cost.realizations = 100;
  p.cost.fluid_reused = true;
  return {{p}};
}

/// `result` with only the errors `outputs` asks for, as the engine returns it.
SceneResult with_errors_of(SceneResult result, const OutputSet& outputs) {
  for (ProbeResult& p : result.probes) {
    if (!outputs.E_dx) p.E_dx.reset();
    if (!outputs.E_dl) p.E_dl.reset();
    if (!outputs.E_discr) p.E_discr.reset();
    if (!outputs.E_smooth) p.E_smooth.reset();
  }
  return result;
}

TEST(ResultJson, CarriesVersionSceneAndEveryRequestedPart) {
  const Scene scene;
  const Json j = result_to_json(scene, sample_result());
  EXPECT_EQ(j["engine_version"], engine_version());
  EXPECT_EQ(j["scene"], scene_to_json(scene));
  ASSERT_EQ(j["probes"].size(), 1u);
  const Json& p = j["probes"][0];
  EXPECT_EQ(p["d_over_R"], 0.25);
  EXPECT_EQ(p["gamma"], 0.8);
  EXPECT_EQ(p["exact_gradient"], 1.0);
  EXPECT_EQ(p["fluid"]["discrete"], 0.91);
  EXPECT_EQ(p["fluid"]["exact_error_estimate"], 1e-15);
  EXPECT_TRUE(p["boundary"]["discrete"].is_null());  // not computed
  EXPECT_EQ(p["errors"]["E_dx"], 1e-3);
  EXPECT_EQ(p["errors"]["E_dl"],
            Json::parse(R"({"mean": 0.5, "std": 0.1, "rms": 0.51, "min": 0.2, "max": 0.8,
                            "stderr": 0.01, "count": 100, "undefined": 2})"));
  ASSERT_TRUE(p["errors"].contains("E_discr"));
  EXPECT_TRUE(p["errors"]["E_discr"].is_null());
  EXPECT_EQ(p["errors"]["E_smooth"], 0.0);
  EXPECT_EQ(p["cost"]["particles"], 50);
  EXPECT_EQ(p["cost"]["realizations"], 100);
  EXPECT_EQ(p["cost"]["fluid_reused"], true);
  EXPECT_EQ(p["cost"]["boundary_reused"], false);
}

TEST(ResultJson, OnlyTheRequestedOutputsAppear) {
  const Scene scene = scene_from_json(Json::parse(R"({"outputs": ["E_dl"]})"));
  const Json p = result_to_json(scene, with_errors_of(sample_result(), scene.outputs))["probes"][0];
  EXPECT_FALSE(p.contains("fluid"));
  EXPECT_FALSE(p.contains("boundary"));
  EXPECT_EQ(p["errors"].size(), 1u);
  EXPECT_TRUE(p["errors"].contains("E_dl"));
  EXPECT_TRUE(p.contains("cost"));
}

// The result of a plane scene, byte for byte: every key of a probe in its fixed order, the
// position and, for a gradient, the vectors included.
constexpr const char* kPlaneResultText =
    R"({"engine_version":"0.3.0","probes":[{"boundary":{"discrete":null,"exact":null,)"
    R"("exact_error_estimate":null},"cost":{"boundary_reused":false,"boundary_seconds":0.0,)"
    R"("faces":0,"fluid_reused":false,"fluid_seconds":0.0,"particles":0,"realizations":1,)"
    R"("runs":0},)"
    R"("d_over_R":0.25,"errors":{"E_discr":null,"E_dl":null,"E_dx":null,"E_smooth":null},)"
    R"("exact_gradient":0.0,"fluid":{"discrete":0.91,"exact":0.9,"exact_error_estimate":1e-15},)"
    R"("gamma":0.5,"position":[0.25,0.0],"vectors":{"boundary":{"discrete":null,"exact":null},)"
    R"("exact_gradient":[0.0,0.0],"fluid":{"discrete":[0.91,0.0],"exact":[0.9,0.0]}}}]})";

TEST(ResultJson, PlaneScenesKeepTheirProbeText) {
  ProbeResult p;
  p.d_over_R = 0.25;
  p.position = Vec3(0.25, 0.0, 0.0);
  p.gamma = 0.5;
  p.fluid = {0.9, 0.91, 1e-15};
  GradientVectors v;
  v.fluid = {Vec3(0.9, 0.0, 0.0), Vec3(0.91, 0.0, 0.0)};
  p.vectors = v;
  // Asked for and undefined: null.
  p.E_dx = p.E_dl = p.E_discr = p.E_smooth = ErrorValue{};
  Json j = result_to_json(Scene{}, {{p}});
  j.erase("scene");
  j["engine_version"] = "0.3.0";  // the version whose format the text is
  EXPECT_EQ(j.dump(), kPlaneResultText);
}

/// A probe off the plane's normal line: its position and the terms as vectors.
SceneResult general_result() {
  SceneResult result = sample_result();
  ProbeResult& p = result.probes[0];
  p.position = Vec3(0.5, -0.25, 0.0);
  GradientVectors v;
  v.fluid = {Vec3(0.9, 0.125, 0.0), Vec3(0.91, 0.0625, 0.0)};
  v.boundary = {Vec3(0.1, -0.125, 0.0), std::nullopt};  // as the scalar: not computed
  v.exact_gradient = Vec3(1.0, 0.0, 0.0);
  p.vectors = v;
  return result;
}

TEST(ResultJson, GeneralScenesCarryThePositionAndTheVectors) {
  const Scene scene = scene_from_json(Json::parse(R"({"probes": {"points": [[0.5, -0.25]]}})"));
  const Json p = result_to_json(scene, general_result())["probes"][0];
  EXPECT_EQ(p["position"], Json::parse("[0.5, -0.25]"));
  EXPECT_EQ(p["vectors"], Json::parse(R"({
      "fluid": {"exact": [0.9, 0.125], "discrete": [0.91, 0.0625]},
      "boundary": {"exact": [0.1, -0.125], "discrete": null},
      "exact_gradient": [1, 0]})"));
  EXPECT_EQ(p["fluid"]["discrete"], 0.91);  // the scalars stay beside the vectors
  EXPECT_EQ(p["d_over_R"], 0.25);
}

TEST(ResultJson, VectorsFollowTheRequestedTerms) {
  const Scene scene = scene_from_json(
      Json::parse(R"({"probes": {"points": [[0.5, -0.25]]}, "outputs": ["E_dx"]})"));
  const Json p = result_to_json(scene, general_result())["probes"][0];
  EXPECT_EQ(p["vectors"], Json::parse(R"({"exact_gradient": [1, 0]})"));
  EXPECT_FALSE(p.contains("fluid"));
}

TEST(ResultJson, EveryGeneralSceneReportsPositions) {
  // Every scene's probes have a position, plane scenes and their 3D kin included, with the
  // scene's dimension as its number of components.
  for (const auto& [text, position] : std::vector<std::pair<const char*, const char*>>{
           {R"({"probes": {"d_over_R": [0.5], "direction": [0, 1]}})", "[0, 0]"},
           {R"({"quantity": "divergence"})", "[0, 0]"},
           {R"({"wall": {"type": "polygon", "vertices": [[0, 1], [0, -1]]},
                "probes": {"points": [[0.5, 0]]}})",
            "[0, 0]"},
           {"{}", "[0, 0]"},
           {R"({"dimension": 3})", "[0, 0, 0]"},
           {R"({"dimension": 3, "probes": {"direction": [0, 0, 1]}})", "[0, 0, 0]"},
       }) {
    const Scene scene = scene_from_json(Json::parse(text));
    const Json p = result_to_json(scene, sample_result())["probes"][0];
    EXPECT_EQ(p["position"], Json::parse(position)) << text;
    EXPECT_FALSE(p.contains("vectors")) << text;  // only when the engine set them
  }
}

TEST(ResultJson, ThreeDimensionalScenesWriteThreeComponents) {
  const Scene scene = scene_from_json(Json::parse(R"({"dimension": 3})"));
  SceneResult result = general_result();
  ProbeResult& p = result.probes[0];
  p.position = Vec3(0.25, 0.0, 0.0);
  p.vectors->fluid = {Vec3(0.9, 0.125, -0.5), Vec3(0.91, 0.0625, -0.25)};
  p.vectors->boundary = {Vec3(0.1, 0.0, 0.0), Vec3(0.125, 0.0, 0.0)};
  p.vectors->exact_gradient = Vec3(1.0, 0.5, 0.75);
  const Json j = result_to_json(scene, result)["probes"][0];
  EXPECT_EQ(j["position"], Json::parse("[0.25, 0, 0]"));
  EXPECT_EQ(j["vectors"], Json::parse(R"({
      "fluid": {"exact": [0.9, 0.125, -0.5], "discrete": [0.91, 0.0625, -0.25]},
      "boundary": {"exact": [0.1, 0, 0], "discrete": [0.125, 0, 0]},
      "exact_gradient": [1, 0.5, 0.75]})"));
}

TEST(SceneJsonGeneral, NumbersBeyondDoubleInTextAreRefusedByTheParser) {
  const auto e = error_of([] {
    parse_json_text(R"({"wall": {"type": "polygon", "vertices": [[0, 1e400], [0, -1]]}})");
  });
  EXPECT_EQ(e.key(), "");
  EXPECT_NE(std::string(e.what()).find("malformed JSON"), std::string::npos) << e.what();
}

}  // namespace
}  // namespace sphbim::io
