// The real `sphbim` binary, run as a user would: exit statuses, messages naming the key,
// parseable outputs, files written in a temporary folder.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "io/json_input.hpp"
#include "test_support.hpp"

namespace sphbim::test {
namespace {

using io::Json;

struct RunOutput {
  int status = -1;
  std::string out, err;
};

/// Runs a shell command, stdout and stderr captured in files of `dir`.
RunOutput run_command(const TempDir& dir, const std::string& shell_command) {
  const auto out = dir.path() / "stdout.txt", err = dir.path() / "stderr.txt";
  const std::string command = shell_command + " >'" + out.string() + "' 2>'" + err.string() + "'";
  const int raw = std::system(command.c_str());
  RunOutput run;
  run.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  run.out = read_file(out);
  run.err = read_file(err);
  return run;
}

/// Runs `sphbim <args>`.
RunOutput run_sphbim(const TempDir& dir, const std::string& args) {
  return run_command(dir, std::string("'") + SPHBIM_BINARY + "' " + args);
}

class Cli : public ::testing::Test {
 protected:
  TempDir dir_;
};

// ---- bad input: status 2, the key named, nothing computed -----------------------------------

struct BadScene {
  std::string name;
  std::string text;
  std::string options;
  std::string expected;  ///< in the message
};
void PrintTo(const BadScene& c, std::ostream* os) {
  *os << c.name;
}

class CliBadScene : public Cli, public ::testing::WithParamInterface<BadScene> {};

TEST_P(CliBadScene, ExitsTwoNamingTheKey) {
  const auto& c = GetParam();
  const auto scene = dir_.write("scene.json", c.text);
  const RunOutput run = run_sphbim(dir_, "eval " + c.options + " '" + scene.string() + "'");
  EXPECT_EQ(run.status, 2) << run.err;
  EXPECT_NE(run.err.find("sphbim: error: "), std::string::npos) << run.err;
  EXPECT_NE(run.err.find(c.expected), std::string::npos) << run.err;
  EXPECT_TRUE(run.out.empty()) << run.out;
}

INSTANTIATE_TEST_SUITE_P(
    Scenes, CliBadScene,
    ::testing::Values(
        BadScene{"Malformed", R"({"particles": )", "", "malformed JSON"},
        BadScene{"NaN", R"({"kernel": {"R": NaN}})", "", "malformed JSON"},
        BadScene{"UnknownKey", R"({"particles": {"disorder": {"sigmaa": 0.1}}})", "",
                 "particles.disorder.sigmaa: unknown key"},
        BadScene{"WrongType", R"({"particles": {"R_over_dx": "4"}})", "",
                 "particles.R_over_dx: expected a number"},
        BadScene{"ZeroSpacing", R"({"particles": {"R_over_dx": 0}})", "", "particles.R_over_dx: "},
        BadScene{"NegativeSpacing", R"({"faces": {"R_over_dl": -1}})", "", "faces.R_over_dl: "},
        BadScene{"ProbeOutside", R"({"probes": {"d_over_R": [0, 1.5]}})", "", "probes.d_over_R"},
        BadScene{"ParticleCap", R"({"particles": {"R_over_dx": 64}})", "--max-particles 100",
                 "particles"},
        // Lengths are computed in units of R and terms are |phi| / R: all of them doubles.
        BadScene{"RadiusBelowRange", R"({"kernel": {"R": 1e-301}})", "", "kernel.R: "},
        BadScene{"RadiusAboveRange", R"({"kernel": {"R": 1e301}})", "", "kernel.R: "},
        BadScene{"TermsBeyondDouble",
                 R"({"kernel": {"R": 1e-200}, "field": {"c": 1e101, "g": [0, 0]}})", "",
                 "kernel.R: "},
        BadScene{"DirectionOfADivergence",
                 R"({"quantity": "divergence", "probes": {"direction": [0, 1]}})", "",
                 "probes.direction: applies to the gradient only"}),
    [](const ::testing::TestParamInfo<BadScene>& param_info) { return param_info.param.name; });

TEST_F(Cli, UnreadableFileIsBadInput) {
  const auto missing = dir_.path() / "missing.json";
  const RunOutput run = run_sphbim(dir_, "eval '" + missing.string() + "'");
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find(missing.string() + ": cannot read"), std::string::npos) << run.err;
  const RunOutput folder = run_sphbim(dir_, "eval '" + dir_.path().string() + "'");
  EXPECT_EQ(folder.status, 2);
  EXPECT_NE(folder.err.find("is a directory"), std::string::npos) << folder.err;
}

TEST_F(Cli, UsageErrorsAreBadInput) {
  EXPECT_EQ(run_sphbim(dir_, "").status, 2);
  EXPECT_EQ(run_sphbim(dir_, "eval").status, 2);
  EXPECT_EQ(run_sphbim(dir_, "frobnicate").status, 2);
  EXPECT_EQ(run_sphbim(dir_, "table1 --rdx two").status, 2);
  EXPECT_EQ(run_sphbim(dir_, "--help").status, 0);
}

TEST_F(Cli, NonPositiveRdxIsBadInput) {
  const RunOutput run = run_sphbim(dir_, "table1 --rdx 2,-1");
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("--rdx"), std::string::npos) << run.err;
}

// ---- eval ----------------------------------------------------------------------------------

TEST_F(Cli, EvalGivesEveryRequestedProbe) {
  const auto scene = dir_.write("scene.json", R"({"probes": {"d_over_R": [0, 0.5]},
                                                   "particles": {"R_over_dx": 4}})");
  const RunOutput run = run_sphbim(dir_, "eval '" + scene.string() + "'");
  ASSERT_EQ(run.status, 0) << run.err;
  const Json result = Json::parse(run.out);
  EXPECT_TRUE(result["engine_version"].is_string());
  ASSERT_EQ(result["probes"].size(), 2u);
  EXPECT_EQ(result["probes"][0]["d_over_R"], 0.0);
  EXPECT_EQ(result["probes"][1]["d_over_R"], 0.5);
  for (const char* e : {"E_dx", "E_dl", "E_discr", "E_smooth"}) {
    EXPECT_TRUE(result["probes"][0]["errors"].contains(e)) << e;
  }
  // The plane's probes have their position and the gradient its vectors, as every scene's.
  EXPECT_EQ(result["probes"][0]["position"], Json::parse("[0, 0]"));
  EXPECT_EQ(result["probes"][1]["position"], Json::parse("[0.5, 0]"));
  for (const Json& p : result["probes"]) {
    ASSERT_TRUE(p.contains("vectors")) << p.dump();
    EXPECT_EQ(p["vectors"]["fluid"]["exact"][0], p["fluid"]["exact"]);
    EXPECT_EQ(p["vectors"]["boundary"]["discrete"][0], p["boundary"]["discrete"]);
    EXPECT_EQ(p["vectors"]["exact_gradient"], Json::parse("[1, 0]"));
    // The default field is affine: the smoothing is exact.
    EXPECT_EQ(p["errors"]["E_smooth"], 0.0);
  }
}

TEST_F(Cli, EvalIn3dTakesADirectionAndWritesThreeComponents) {
  const auto scene = dir_.write("scene3d.json", R"({"dimension": 3,
      "field": {"type": "affine", "c": 1, "g": [1, 0.5, -0.25]},
      "probes": {"d_over_R": [0.5], "direction": [0, 0, 1]}})");
  const RunOutput run = run_sphbim(dir_, "eval '" + scene.string() + "'");
  ASSERT_EQ(run.status, 0) << run.err;
  const Json p = Json::parse(run.out)["probes"][0];
  EXPECT_EQ(p["position"], Json::parse("[0.5, 0, 0]"));
  EXPECT_EQ(p["vectors"]["exact_gradient"], Json::parse("[1, 0.5, -0.25]"));
  EXPECT_EQ(p["vectors"]["fluid"]["exact"].size(), 3u);
  // The scalars are the components along the direction, e_z.
  EXPECT_EQ(p["exact_gradient"], -0.25);
  EXPECT_EQ(p["fluid"]["discrete"], p["vectors"]["fluid"]["discrete"][2]);
  EXPECT_EQ(p["boundary"]["exact"], p["vectors"]["boundary"]["exact"][2]);
  EXPECT_EQ(p["errors"]["E_smooth"], 0.0);  // affine
}

TEST_F(Cli, EvalResolvesFieldsAtTheWallAndATinyR) {
  // phi = (x^2 - y^2)/2 and sin(x + y) at the wall, and R = 1e-150: all within double
  // precision once every length is in units of R.
  for (const char* text : {
           R"({"field": {"type": "quadratic", "c": 0, "g": [0, 0], "H": [[1, 0], [0, -1]]},
               "probes": {"d_over_R": [0, 0.5]}})",
           R"({"field": {"type": "sine", "A": 1, "k": [1, 1], "p": 0},
               "probes": {"d_over_R": [0, 0.5]}})",
       }) {
    const auto scene = dir_.write("scene.json", text);
    const RunOutput run = run_sphbim(dir_, "eval '" + scene.string() + "'");
    ASSERT_EQ(run.status, 0) << text << "\n" << run.err;
    for (const Json& p : Json::parse(run.out)["probes"]) {
      // grad phi = <grad phi> + E_smooth, with <grad phi> = F + B.
      const double total = p["fluid"]["exact"].get<double>() +
                           p["boundary"]["exact"].get<double>() +
                           p["errors"]["E_smooth"].get<double>();
      EXPECT_NEAR(total, p["exact_gradient"].get<double>(), 1e-12) << text;
      EXPECT_TRUE(p["errors"]["E_dx"].is_number()) << text;
      EXPECT_TRUE(p["errors"]["E_discr"].is_number()) << text;
    }
  }
  // phi = 1 + x/R keeps its shape at every R: the relative errors are those of R = 1.
  const auto unit = dir_.write("unit.json", R"({"probes": {"d_over_R": [0, 0.5]}})");
  const auto tiny = dir_.write("tiny.json", R"({"kernel": {"R": 1e-150},
      "field": {"c": 1, "g": [1e150, 0]}, "probes": {"d_over_R": [0, 0.5]}})");
  const RunOutput a = run_sphbim(dir_, "eval '" + unit.string() + "'");
  const RunOutput b = run_sphbim(dir_, "eval '" + tiny.string() + "'");
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  const Json pa = Json::parse(a.out)["probes"], pb = Json::parse(b.out)["probes"];
  ASSERT_EQ(pb.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    // A relative error is a ratio of terms of size 1: the same to their round-off.
    for (const char* e : {"E_dx", "E_dl"}) {
      EXPECT_NEAR(pb[i]["errors"][e].get<double>(), pa[i]["errors"][e].get<double>(), 1e-14) << e;
    }
    EXPECT_NEAR(pb[i]["fluid"]["exact"].get<double>() * 1e-150,
                pa[i]["fluid"]["exact"].get<double>(), 1e-12);
  }
  EXPECT_EQ(pb[1]["position"][0], 0.5e-150);
}

TEST_F(Cli, EvalGivesNullForARelativeErrorOfAVanishingReference) {
  // sin(x + 2y) is odd along the wall through the probe: B = 0 up to its estimate, so
  // E_dl = |eps_dl / B| is undefined, while F and E_dx are not.
  const auto scene = dir_.write("odd.json", R"({
      "field": {"type": "sine", "A": 1, "k": [1, 2], "p": 0}, "probes": {"d_over_R": [0.3]}})");
  const RunOutput run = run_sphbim(dir_, "eval '" + scene.string() + "'");
  ASSERT_EQ(run.status, 0) << run.err;
  const Json p = Json::parse(run.out)["probes"][0];
  EXPECT_LE(std::abs(p["boundary"]["exact"].get<double>()),
            p["boundary"]["exact_error_estimate"].get<double>());
  ASSERT_TRUE(p["errors"].contains("E_dl"));
  EXPECT_TRUE(p["errors"]["E_dl"].is_null());
  EXPECT_TRUE(p["errors"]["E_dx"].is_number());
}

TEST_F(Cli, EvalReadsStandardInput) {
  const auto scene = dir_.write("scene.json", R"({"outputs": ["E_dl"]})");
  const RunOutput run = run_sphbim(dir_, "eval - <'" + scene.string() + "'");
  ASSERT_EQ(run.status, 0) << run.err;
  const Json result = Json::parse(run.out);
  EXPECT_EQ(result["probes"][0]["errors"].size(), 1u);
  EXPECT_FALSE(result["probes"][0].contains("fluid"));
}

TEST_F(Cli, EvalTakesADocumentUpToTheLimitAndRefusesOneByteMore) {
  // The input is read in chunks up to the limit (8 MiB) and one byte beyond: a scene padded to
  // exactly the limit evaluates, from a file and from standard input; one byte more is refused.
  constexpr std::size_t kLimit = 8u << 20;
  const std::string scene = R"({"outputs": ["E_dl"]})";
  const auto at_limit =
      dir_.write("at_limit.json", scene + std::string(kLimit - scene.size(), ' '));
  const auto beyond =
      dir_.write("beyond.json", scene + std::string(kLimit - scene.size() + 1, ' '));
  for (const std::string& input :
       {"'" + at_limit.string() + "'", "- <'" + at_limit.string() + "'"}) {
    const RunOutput run = run_sphbim(dir_, "eval " + input);
    EXPECT_EQ(run.status, 0) << input << ": " << run.err;
  }
  for (const std::string& input : {"'" + beyond.string() + "'", "- <'" + beyond.string() + "'"}) {
    const RunOutput run = run_sphbim(dir_, "eval " + input);
    EXPECT_EQ(run.status, 2) << input << ": " << run.err;
    EXPECT_NE(run.err.find("8388608"), std::string::npos) << run.err;
  }
}

TEST_F(Cli, EvalAtACornerGivesPositionsVectorsAndTheDivergence) {
  // A 90-degree corner (fluid in x > 0, y > 0), probes along its bisector.
  const auto scene = dir_.write("corner.json", R"({
      "wall": {"type": "polygon", "vertices": [[0, 4], [0, 0], [4, 0]]},
      "field": {"type": "quadratic", "c": 1, "g": [1, 0.5], "H": [[1, 0], [0, 1]]},
      "probes": {"segment": {"from": [0, 0], "to": [0.5, 0.5], "count": 3},
                 "direction": [0, 1]}})");
  const RunOutput run = run_sphbim(dir_, "eval '" + scene.string() + "'");
  ASSERT_EQ(run.status, 0) << run.err;
  const Json result = Json::parse(run.out);
  ASSERT_EQ(result["probes"].size(), 3u);
  const Json& mid = result["probes"][1];
  EXPECT_EQ(mid["position"], Json::parse("[0.25, 0.25]"));
  EXPECT_NEAR(mid["d_over_R"].get<double>(), 0.25, 1e-15);  // distance to the wall over R
  // The reported scalars are the y components of the vectors.
  EXPECT_EQ(mid["fluid"]["exact"], mid["vectors"]["fluid"]["exact"][1]);
  EXPECT_NEAR(mid["exact_gradient"].get<double>(), 0.5 + 0.25, 1e-15);
  EXPECT_TRUE(result["probes"][0]["errors"]["E_dx"].is_number());

  const auto div = dir_.write("div.json", R"({
      "wall": {"type": "polygon", "vertices": [[0, 4], [0, 0], [4, 0]]},
      "quantity": "divergence",
      "field": {"type": "vector", "x": {"type": "affine", "c": 0, "g": [2, 0]},
                "y": {"type": "affine", "c": 1, "g": [0, 3]}},
      "probes": {"points": [[0.3, 0.2]]}})");
  const RunOutput d = run_sphbim(dir_, "eval '" + div.string() + "'");
  ASSERT_EQ(d.status, 0) << d.err;
  const Json p = Json::parse(d.out)["probes"][0];
  EXPECT_EQ(p["exact_gradient"], 5.0);      // div u = 2 + 3
  EXPECT_EQ(p["errors"]["E_smooth"], 0.0);  // affine: smoothed exactly
  EXPECT_FALSE(p.contains("vectors"));
}

TEST_F(Cli, EvalRefusesAProbeOutsideAPolygonNamingIt) {
  const auto scene = dir_.write("outside.json", R"({
      "wall": {"type": "polygon", "vertices": [[0, 4], [0, 0], [4, 0]]},
      "probes": {"points": [[0.2, 0.2], [-0.1, 0.5]]}})");
  const RunOutput run = run_sphbim(dir_, "eval '" + scene.string() + "'");
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("probes.points[1]"), std::string::npos) << run.err;
}

// ---- sweep ---------------------------------------------------------------------------------

constexpr const char* kSpec = R"({
  "base": {"probes": {"d_over_R": [0, 0.5]}},
  "axes": [{"key": "particles.R_over_dx", "list": [2, 3]},
           {"key": "faces.R_over_dl", "geometric": {"start": 2, "ratio": 2, "count": 3}}]})";

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::size_t files_in(const std::filesystem::path& dir) {
  return static_cast<std::size_t>(std::distance(std::filesystem::directory_iterator(dir), {}));
}

TEST_F(Cli, SweepAtACornerWritesThePositions) {
  const auto spec = dir_.write("corner_spec.json", R"({
      "base": {"wall": {"type": "polygon", "vertices": [[0, 4], [0, 0], [4, 0]]},
               "probes": {"points": [[0.25, 0.25], [0.5, 0.1]]}},
      "axes": [{"key": "particles.R_over_dx", "list": [4, 8]},
               {"key": "faces.R_over_dl", "list": [2, 4]}]})");
  const auto out = dir_.path() / "corner.csv";
  const RunOutput run =
      run_sphbim(dir_, "sweep '" + spec.string() + "' --out '" + out.string() + "'");
  ASSERT_EQ(run.status, 0) << run.err;
  const auto lines = lines_of(read_file(out));
  ASSERT_EQ(lines.size(), 1u + 4 * 2);
  EXPECT_EQ(
      lines[0].rfind("particles.R_over_dx,faces.R_over_dl,d_over_R,position_x,position_y,", 0), 0u)
      << lines[0];
  EXPECT_NE(lines[2].find(",0.5,0.10000000000000001,"), std::string::npos) << lines[2];
}

TEST_F(Cli, A3dSweepsCsvRowsHoldTheProbesZ) {
  const auto spec = dir_.write("box.json", R"({
      "base": {"dimension": 3,
               "wall": {"type": "mesh", "fluid": "inside",
                        "vertices": [[0,0,0],[4,0,0],[4,4,0],[0,4,0],[0,0,4],[4,0,4],[4,4,4],[0,4,4]],
                        "triangles": [[0,2,1],[0,3,2],[4,5,6],[4,6,7],[0,1,5],[0,5,4],
                                      [1,2,6],[1,6,5],[2,3,7],[2,7,6],[3,0,4],[3,4,7]]},
               "probes": {"points": [[0, 0, 2.5], [0.5, 1, 0.25]]}},
      "axes": [{"key": "particles.R_over_dx", "list": [4]}]})");
  const auto out = dir_.path() / "box.csv";
  const RunOutput run =
      run_sphbim(dir_, "sweep '" + spec.string() + "' --out '" + out.string() + "'");
  ASSERT_EQ(run.status, 0) << run.err;
  const auto lines = lines_of(read_file(out));
  ASSERT_EQ(lines.size(), 1u + 2);
  EXPECT_EQ(
      lines[0].rfind("particles.R_over_dx,d_over_R,position_x,position_y,position_z,gamma,", 0), 0u)
      << lines[0];
  EXPECT_EQ(lines[1].rfind("4,0,0,0,2.5,", 0), 0u) << lines[1];  // on the edge
  EXPECT_EQ(lines[2].rfind("4,0.25,0.5,1,0.25,", 0), 0u) << lines[2];
}

TEST_F(Cli, SweepWritesOneCsvRowPerPointAndProbe) {
  const auto spec = dir_.write("spec.json", kSpec);
  const auto out = dir_.path() / "out" / "sweep.csv";
  std::filesystem::create_directories(out.parent_path());
  const RunOutput run =
      run_sphbim(dir_, "sweep '" + spec.string() + "' --out '" + out.string() + "'");
  ASSERT_EQ(run.status, 0) << run.err;
  const auto lines = lines_of(read_file(out));
  ASSERT_EQ(lines.size(), 1u + 2 * 3 * 2);  // header + points x probes
  // Every probe's position follows d_over_R: (d, 0) on the plane's normal line.
  EXPECT_EQ(lines[0].rfind(
                "particles.R_over_dx,faces.R_over_dl,d_over_R,position_x,position_y,gamma,", 0),
            0u)
      << lines[0];
  EXPECT_EQ(lines[1].rfind("2,2,0,0,0,", 0), 0u) << lines[1];
  EXPECT_EQ(lines[2].rfind("2,2,0.5,0.5,0,", 0), 0u) << lines[2];
  // No disorder: the header has no statistics column, every row as many cells as it.
  EXPECT_EQ(lines[0].find("_std"), std::string::npos) << lines[0];
  for (const std::string& line : lines)
    EXPECT_EQ(std::count(line.begin(), line.end(), ','),
              std::count(lines[0].begin(), lines[0].end(), ','));
  EXPECT_EQ(lines[3].rfind("2,4,0,0,0,", 0), 0u) << lines[3];  // the last axis varies fastest
  EXPECT_EQ(files_in(out.parent_path()), 1u);                  // no temporary file left behind
  EXPECT_NE(run.err.find("6 points"), std::string::npos) << run.err;
}

TEST_F(Cli, SweepSharesTermsBetweenPoints) {
  // 2 R/dx x 3 R/dl, 2 probes: one evaluator computes 2 x 2 fluid and 3 x 2 boundary terms,
  // not 6 x 2 of each.
  const auto spec = dir_.write("spec.json", kSpec);
  const auto out = dir_.path() / "sweep.csv";
  const RunOutput run =
      run_sphbim(dir_, "sweep '" + spec.string() + "' --out '" + out.string() + "'");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.err.find("discrete terms computed: 4 fluid, 6 boundary"), std::string::npos)
      << run.err;
}

TEST_F(Cli, SweepWritesJsonWithHashes) {
  const auto spec = dir_.write("spec.json", kSpec);
  const auto out = dir_.path() / "sweep.json";
  const RunOutput run =
      run_sphbim(dir_, "sweep '" + spec.string() + "' --progress --out '" + out.string() + "'");
  ASSERT_EQ(run.status, 0) << run.err;
  const Json j = Json::parse(read_file(out));
  EXPECT_EQ(j["spec"], Json::parse(kSpec));
  EXPECT_TRUE(j["engine_version"].is_string());
  ASSERT_EQ(j["points"].size(), 6u);
  EXPECT_EQ(j["points"][5]["index"], 5);
  EXPECT_EQ(j["points"][5]["parameters"]["faces.R_over_dl"], 8.0);
  EXPECT_EQ(j["points"][5]["hash"].get<std::string>().size(), 64u);
  EXPECT_NE(j["points"][0]["hash"], j["points"][1]["hash"]);
  EXPECT_EQ(j["points"][0]["result"]["probes"].size(), 2u);
  EXPECT_NE(run.err.find("6/6"), std::string::npos) << run.err;  // the bar was drawn
}

TEST_F(Cli, SweepWritesTheServiceDatabase) {
  // The .db output is the service's SQLite schema: every point done, one result per hash.
  const auto spec = dir_.write("spec.json", kSpec);
  const auto out = dir_.path() / "sweep.db";
  const RunOutput run =
      run_sphbim(dir_, "sweep '" + spec.string() + "' --out '" + out.string() + "'");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(read_file(out).rfind("SQLite format 3", 0), 0u);
  const RunOutput query =
      run_command(dir_, "sqlite3 '" + out.string() +
                            "' \"select state, count(*) from points group by state;"
                            " select count(*) from results;\"");
  ASSERT_EQ(query.status, 0) << query.err;
  EXPECT_EQ(query.out, "done|6\n6\n");
}

// ---- --threads: the same output, bit for bit, but for the timing columns --------------------

// 3 R/dx x 6 R/dl x 3 probes with 6 realizations: every fluid term shared by 6 points, every
// boundary term by 3.
constexpr const char* kDisorderSpec = R"({
    "base": {"probes": {"d_over_R": [0, 0.3, 0.7]},
             "particles": {"disorder": {"sigma": 0.03, "seed": 5, "realizations": 6}}},
    "axes": [{"key": "particles.R_over_dx", "list": [4, 6, 8]},
             {"key": "faces.R_over_dl", "list": [2, 3, 4, 5, 6, 7]}]})";

/// A CSV without its timing columns (every column named *_seconds).
std::string csv_without_timing(const std::string& text) {
  const auto lines = lines_of(text);
  auto cells = [](const std::string& line) {
    std::vector<std::string> out;
    std::istringstream in(line);
    for (std::string cell; std::getline(in, cell, ',');) out.push_back(cell);
    return out;
  };
  const std::vector<std::string> header = cells(lines.at(0));
  std::string kept;
  for (const std::string& line : lines) {
    const std::vector<std::string> row = cells(line);
    for (std::size_t c = 0; c < row.size(); ++c)
      if (header.at(c).find("seconds") == std::string::npos) kept += row[c] + ",";
    kept += "\n";
  }
  return kept;
}

/// A JSON document without its timing members (every key naming seconds).
Json without_timing(Json j) {
  if (j.is_object()) {
    Json out = Json::object();
    for (auto it = j.begin(); it != j.end(); ++it)
      if (it.key().find("seconds") == std::string::npos) out[it.key()] = without_timing(*it);
    return out;
  }
  if (j.is_array()) {
    Json out = Json::array();
    for (const Json& e : j) out.push_back(without_timing(e));
    return out;
  }
  return j;
}

/// The rows of a sweep database but for their times: points, scenes, and each result's JSON.
std::string database_without_timing(const TempDir& dir, const std::filesystem::path& db) {
  const RunOutput q = run_command(
      dir, "sqlite3 '" + db.string() +
               "' \"select idx, hash, parameters, state, attempts, reused from points order by"
               " idx; select hash, engine_version, scene from scenes order by hash;"
               " select hash, engine_version, result from results order by hash;\"");
  EXPECT_EQ(q.status, 0) << q.err;
  std::string out;
  for (const std::string& line : lines_of(q.out)) {
    const auto brace = line.find("|{\"engine_version\"");
    out += brace == std::string::npos
               ? line
               : line.substr(0, brace + 1) +
                     without_timing(Json::parse(line.substr(brace + 1))).dump();
    out += "\n";
  }
  return out;
}

TEST_F(Cli, SweepGivesTheSameOutputForEveryThreadCount) {
  const auto spec = dir_.write("spec.json", kDisorderSpec);
  std::string counts;  // "discrete terms computed: ..." of --threads 1
  for (const std::string ext : {"csv", "json", "db"}) {
    std::string first;
    for (const int threads : {1, 2, 3}) {
      SCOPED_TRACE(ext + ", --threads " + std::to_string(threads));
      const auto out = dir_.path() / ("sweep" + std::to_string(threads) + "." + ext);
      const RunOutput run =
          run_sphbim(dir_, "sweep '" + spec.string() + "' --threads " + std::to_string(threads) +
                               " --out '" + out.string() + "'");
      ASSERT_EQ(run.status, 0) << run.err;
      // Each shared term computed once, whatever the threads: 3 x 3 fluid, 6 x 3 boundary.
      const auto at = run.err.find("discrete terms computed:");
      ASSERT_NE(at, std::string::npos) << run.err;
      const std::string line = run.err.substr(at, run.err.find(';', at) - at);
      EXPECT_EQ(line, "discrete terms computed: 9 fluid, 18 boundary");
      const std::string text = ext == "csv"    ? csv_without_timing(read_file(out))
                               : ext == "json" ? without_timing(Json::parse(read_file(out))).dump()
                                               : database_without_timing(dir_, out);
      if (threads == 1) {
        first = text;
        ASSERT_NE(first.find("E_dx"), std::string::npos) << first.substr(0, 400);
      } else {
        EXPECT_EQ(text, first);
      }
    }
  }
}

TEST_F(Cli, SweepRefusesThreadsBelowOneBeforeAnyFile) {
  const auto spec = dir_.write("spec.json", kSpec);
  for (const std::string threads : {"0", "-1"}) {
    const auto out = dir_.path() / "sweep.csv";
    const RunOutput run = run_sphbim(dir_, "sweep '" + spec.string() + "' --threads " + threads +
                                               " --out '" + out.string() + "'");
    EXPECT_EQ(run.status, 2) << threads;
    EXPECT_NE(run.err.find("--threads"), std::string::npos) << run.err;
    EXPECT_FALSE(std::filesystem::exists(out));
    EXPECT_EQ(files_in(dir_.path()), 3u);  // spec.json, stdout.txt, stderr.txt
  }
}

TEST_F(Cli, EvalGivesTheSameBitsForEveryThreadCount) {
  const auto scene = dir_.write("scene.json", R"({"particles": {"R_over_dx": 12,
      "disorder": {"sigma": 0.03, "seed": 9, "realizations": 16}},
      "probes": {"d_over_R": [0, 0.4]}})");
  const RunOutput one = run_sphbim(dir_, "eval --threads 1 '" + scene.string() + "'");
  ASSERT_EQ(one.status, 0) << one.err;
  for (const std::string threads : {"2", "3"}) {
    const RunOutput run =
        run_sphbim(dir_, "eval --threads " + threads + " '" + scene.string() + "'");
    ASSERT_EQ(run.status, 0) << run.err;
    EXPECT_EQ(without_timing(Json::parse(run.out)).dump(),
              without_timing(Json::parse(one.out)).dump());
  }
  EXPECT_EQ(run_sphbim(dir_, "eval --threads 0 '" + scene.string() + "'").status, 2);
}

TEST_F(Cli, SweepRefusesAnUnsupportedExtensionBeforeWork) {
  const auto spec = dir_.write("spec.json", kSpec);
  const auto out = dir_.path() / "sweep.txt";
  const RunOutput run =
      run_sphbim(dir_, "sweep '" + spec.string() + "' --out '" + out.string() + "'");
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("--out: unsupported extension \".txt\""), std::string::npos) << run.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST_F(Cli, SweepRefusesABadAxisKey) {
  const auto spec =
      dir_.write("spec.json", R"({"axes": [{"key": "particles.R_over_dxx", "list": [2]}]})");
  const auto out = dir_.path() / "sweep.csv";
  const RunOutput run =
      run_sphbim(dir_, "sweep '" + spec.string() + "' --out '" + out.string() + "'");
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("axes[0].key"), std::string::npos) << run.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST_F(Cli, SweepRefusesABadPointBeforeWork) {
  const auto spec = dir_.write("spec.json", R"({"axes": [
      {"key": "particles.R_over_dx", "list": [2, 4]},
      {"key": "faces.R_over_dl", "list": [2, 3]}]})");
  const auto out = dir_.path() / "sweep.csv";
  const RunOutput run =
      run_sphbim(dir_, "sweep '" + spec.string() + "' --max-points 3 --out '" + out.string() + "'");
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("axes: the sweep has 4 points"), std::string::npos) << run.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST_F(Cli, SweepIntoAMissingFolderIsBadInput) {
  const auto spec = dir_.write("spec.json", kSpec);
  const auto out = dir_.path() / "no" / "such" / "sweep.csv";
  const RunOutput run =
      run_sphbim(dir_, "sweep '" + spec.string() + "' --out '" + out.string() + "'");
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("--out: cannot write"), std::string::npos) << run.err;
}

// ---- table1 --------------------------------------------------------------------------------

TEST_F(Cli, Table1JsonHasThePapersFiveRows) {
  const RunOutput run = run_sphbim(dir_, "table1 --json");
  ASSERT_EQ(run.status, 0) << run.err;
  const Json rows = Json::parse(run.out);
  ASSERT_EQ(rows.size(), 5u);
  for (const Json& row : rows) {
    for (const char* key : {"R_over_dx", "R_over_dl", "dl_over_dx", "paper_R_over_dl"}) {
      EXPECT_TRUE(row[key].is_number()) << key << " in " << row.dump();
    }
  }
  EXPECT_EQ(rows[0]["R_over_dx"], 2.0);
  EXPECT_EQ(rows[4]["R_over_dx"], 4.0);
}

TEST_F(Cli, Table1TakesABaseSceneWithDisorder) {
  // Disorder raises the particle error, so the matching faces may be coarser (smaller R/dl).
  const auto scene = dir_.write(
      "scene.json", R"({"particles": {"disorder": {"sigma": 0.05, "realizations": 100}}})");
  const RunOutput ordered = run_sphbim(dir_, "table1 --json --rdx 4");
  const RunOutput disordered =
      run_sphbim(dir_, "table1 --json --rdx 4 --scene '" + scene.string() + "'");
  ASSERT_EQ(ordered.status, 0) << ordered.err;
  ASSERT_EQ(disordered.status, 0) << disordered.err;
  const double ordered_rdl = Json::parse(ordered.out)[0]["R_over_dl"];
  const double disordered_rdl = Json::parse(disordered.out)[0]["R_over_dl"];
  EXPECT_LT(disordered_rdl, ordered_rdl - 0.05);
  const auto bad = dir_.write("bad.json", R"({"particles": {"disorder": {"sigmaa": 0.05}}})");
  const RunOutput refused = run_sphbim(dir_, "table1 --scene '" + bad.string() + "'");
  EXPECT_EQ(refused.status, 2);
  EXPECT_NE(refused.err.find("particles.disorder.sigmaa"), std::string::npos) << refused.err;
}

TEST_F(Cli, Table1ChosenRdxNotInThePaperHasNullPaperValue) {
  const RunOutput run = run_sphbim(dir_, "table1 --json --rdx 2,5");
  ASSERT_EQ(run.status, 0) << run.err;
  const Json rows = Json::parse(run.out);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_TRUE(rows[0]["paper_R_over_dl"].is_number());
  EXPECT_TRUE(rows[1]["paper_R_over_dl"].is_null());
}

TEST_F(Cli, Table1SearchesTheIntervalItIsGiven) {
  // A mesh face of 6 R by 6 R is cut into sub-triangles of its diagonal over n: at R/dx = 2 the
  // first subdivision as accurate as the particles lies below R/dl = 1, the default start.
  const std::string cube =
      R"({"dimension": 3, "wall": {"type": "mesh", "fluid": "inside",
            "vertices": [[0,0,0],[6,0,0],[6,6,0],[0,6,0],[0,0,6],[6,0,6],[6,6,6],[0,6,6]],
            "triangles": [[0,2,1],[0,3,2],[4,5,6],[4,6,7],[0,1,5],[0,5,4],
                          [1,2,6],[1,6,5],[2,3,7],[2,7,6],[3,0,4],[3,4,7]]},
          "probes": {"points": [[0, 3, 3]]}})";
  const std::string scene = "--scene '" + dir_.write("cube.json", cube).string() + "'";
  const RunOutput from_one = run_sphbim(dir_, "table1 --json --rdx 2 " + scene);
  EXPECT_EQ(from_one.status, 3) << from_one.err;
  EXPECT_NE(from_one.err.find("already as accurate"), std::string::npos) << from_one.err;
  const RunOutput wider = run_sphbim(dir_, "table1 --json --rdx 2 --rdl-min 0.1 " + scene);
  ASSERT_EQ(wider.status, 0) << wider.err;
  const double rdl = Json::parse(wider.out)[0]["R_over_dl"];
  EXPECT_GT(rdl, 0.1);
  EXPECT_LT(rdl, 1.0);
  const std::pair<const char*, const char*> refusals[] = {{"--rdl-min 0", "--rdl-min"},
                                                          {"--rdl-min nan", "--rdl-min"},
                                                          {"--rdl-max 0.5", "--rdl-max"},
                                                          {"--rdl-min 2 --rdl-max 2", "--rdl-max"}};
  for (const auto& [bad, option] : refusals) {
    const RunOutput refused = run_sphbim(dir_, std::string("table1 --rdx 2 ") + bad);
    EXPECT_EQ(refused.status, 2) << bad;
    EXPECT_NE(refused.err.find(option), std::string::npos) << bad << ": " << refused.err;
  }
}

TEST_F(Cli, Table1PrintsAReadableTable) {
  const RunOutput run = run_sphbim(dir_, "table1");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("R/dl (paper)"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("5 rows in"), std::string::npos) << run.out;
}

}  // namespace
}  // namespace sphbim::test
