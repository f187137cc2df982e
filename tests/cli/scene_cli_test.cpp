// `sphbim scene`, run as a user would: the default picture is Fig. 1's configuration and draws
// as many particles and face points as `sphbim eval` of that scene counts; --html holds the same
// SVG; a polygon wall with segment probes; and every bad input exits 2 naming the option or key,
// leaving no file half written, none replaced and no temporary behind.

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>

#include "io/json_input.hpp"
#include "svg_counts.hpp"
#include "test_support.hpp"

namespace sphbim::test {
namespace {

using io::Json;
using test_support::SceneCounts;

struct SceneRun {
  int status = -1;
  std::string out, err;
};

SceneRun run_sphbim(const TempDir& dir, const std::string& args) {
  const auto out = dir.path() / "stdout.txt", err = dir.path() / "stderr.txt";
  const std::string command = std::string("'") + SPHBIM_BINARY + "' " + args + " >'" +
                              out.string() + "' 2>'" + err.string() + "'";
  const int raw = std::system(command.c_str());
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, read_file(out), read_file(err)};
}

std::string quoted(const std::filesystem::path& p) {
  return "'" + p.string() + "'";
}

/// Fig. 1's configuration as a scene file: R/dx = 3, R/dl = 1.5, delta = 0.05, probes every
/// R/10 up to d = R.
constexpr const char* kFig1 = R"({"particles": {"R_over_dx": 3, "disorder": {"sigma": 0.05}},
  "faces": {"R_over_dl": 1.5},
  "probes": {"d_over_R": [0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1]}})";

class SceneCli : public ::testing::Test {
 protected:
  /// The particles and face points `sphbim eval` counts in the support of each probe.
  std::vector<std::pair<std::int64_t, std::int64_t>> eval_costs(const std::filesystem::path& s) {
    const SceneRun run = run_sphbim(dir_, "eval " + quoted(s));
    EXPECT_EQ(run.status, 0) << run.err;
    std::vector<std::pair<std::int64_t, std::int64_t>> out;
    const Json result = io::parse_json_text(run.out);
    for (const Json& p : result.at("probes"))
      out.emplace_back(p.at("cost").at("particles"), p.at("cost").at("faces"));
    return out;
  }
  /// The files left in the folder, but the runner's own.
  std::vector<std::string> files() const {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(dir_.path())) {
      const std::string name = e.path().filename().string();
      if (name != "stdout.txt" && name != "stderr.txt") names.push_back(name);
    }
    std::sort(names.begin(), names.end());
    return names;
  }
  TempDir dir_;
};

TEST_F(SceneCli, TheDefaultIsFig1AndDrawsWhatTheEngineCounts) {
  const auto fig1 = dir_.write("fig1.json", kFig1);
  const auto costs = eval_costs(fig1);
  ASSERT_EQ(costs.size(), 11u);
  const auto svg = dir_.path() / "fig1.svg", from_file = dir_.path() / "from_file.svg";
  const SceneRun run = run_sphbim(dir_, "scene --svg " + quoted(svg));
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_TRUE(run.out.empty());
  EXPECT_NE(run.err.find("probe 0 of 11, realization 0 of 1"), std::string::npos) << run.err;
  // The default is that scene, to the byte.
  ASSERT_EQ(run_sphbim(dir_, "scene " + quoted(fig1) + " --svg " + quoted(from_file)).status, 0);
  const std::string text = read_file(svg);
  EXPECT_EQ(text, read_file(from_file));
  const SceneCounts c = SceneCounts::of(text);
  EXPECT_EQ(static_cast<std::int64_t>(c.particles), costs[0].first);
  EXPECT_EQ(static_cast<std::int64_t>(c.face_points_in), costs[0].second);
  EXPECT_EQ(c.probes + c.selected, 11u);
  EXPECT_EQ(c.selected, 1u);
  EXPECT_EQ(c.support, 1u);
  EXPECT_GT(c.faces, 0u);
  EXPECT_EQ(c.face_ends, 2 * c.faces);
  // Each probe of the segment, drawn from standard input.
  for (const std::size_t probe : {5u, 10u}) {
    const auto file = dir_.path() / ("probe" + std::to_string(probe) + ".svg");
    const SceneRun p = run_sphbim(dir_, "scene - --probe " + std::to_string(probe) + " --svg " +
                                            quoted(file) + " < " + quoted(fig1));
    ASSERT_EQ(p.status, 0) << p.err;
    const SceneCounts k = SceneCounts::of(read_file(file));
    EXPECT_EQ(static_cast<std::int64_t>(k.particles), costs[probe].first) << probe;
    EXPECT_EQ(static_cast<std::int64_t>(k.face_points_in), costs[probe].second) << probe;
  }
}

TEST_F(SceneCli, HtmlHoldsTheSameSvg) {
  const auto svg = dir_.path() / "s.svg", html = dir_.path() / "s.html";
  const SceneRun run =
      run_sphbim(dir_, "scene --probe 4 --svg " + quoted(svg) + " --html " + quoted(html));
  ASSERT_EQ(run.status, 0) << run.err;
  const std::string s = read_file(svg), h = read_file(html);
  EXPECT_EQ(h.rfind("<!doctype html>", 0), 0u);
  EXPECT_NE(h.find(s.substr(s.find("<svg"))), std::string::npos);
  EXPECT_NE(h.find("<h1>sphbim scene: Fig. 1's configuration, probe 4</h1>"), std::string::npos)
      << h.substr(0, 400);
}

// A 3D mesh scene under disorder as a VTK file, read back by VTK's own XML reader: the box's
// 12 triangles, as many face points and particles as `sphbim eval` counts for the drawn probe
// (the face points on the box with unit normals out of it, the particles inside it and the
// support), and every probe, the drawn one marked.
TEST_F(SceneCli, A3dSceneIsAVtkFileThatVtkReads) {
  const auto scene = dir_.write("box.json", R"({"dimension": 3,
    "wall": {"type": "mesh", "fluid": "inside",
             "vertices": [[0,0,0],[4,0,0],[4,4,0],[0,4,0],[0,0,4],[4,0,4],[4,4,4],[0,4,4]],
             "triangles": [[0,2,1],[0,3,2],[4,5,6],[4,6,7],[0,1,5],[0,5,4],
                           [1,2,6],[1,6,5],[2,3,7],[2,7,6],[3,0,4],[3,4,7]]},
    "particles": {"R_over_dx": 5, "offset": [0.5, 0.5, 0.5],
                  "disorder": {"sigma": 0.02, "seed": 4, "realizations": 3}},
    "faces": {"R_over_dl": 2, "points_per_face": 2},
    "probes": {"points": [[2, 2, 2], [0, 0.3, 2], [0.2, 0.2, 0.2]]}})");
  const auto costs = eval_costs(scene);
  ASSERT_EQ(costs.size(), 3u);
  for (const std::size_t probe : {1u, 2u}) {
    const auto vtp = dir_.path() / ("box" + std::to_string(probe) + ".vtp");
    const SceneRun run = run_sphbim(dir_, "scene " + quoted(scene) + " --vtk " + quoted(vtp) +
                                              " --probe " + std::to_string(probe));
    ASSERT_EQ(run.status, 0) << run.err;
    const std::string reader = std::string(SPHBIM_VTP_READER) + " " + quoted(vtp);
    const auto read_out = dir_.path() / "read.json";
    ASSERT_EQ(std::system((reader + " > " + quoted(read_out)).c_str()), 0)
        << reader << ": VTK (python3-vtk9, scripts/packages.txt) could not read it";
    const Json v = io::parse_json_text(read_file(read_out));
    const std::int64_t particles = v.at("cells_of_role").at("2");
    const std::int64_t face_points = v.at("cells_of_role").at("1");
    // Disorder: the engine reports the mean over 3 realizations, the picture draws the first.
    EXPECT_NEAR(static_cast<double>(particles), static_cast<double>(costs[probe].first),
                0.1 * static_cast<double>(costs[probe].first))
        << probe;
    EXPECT_EQ(face_points, costs[probe].second) << probe;
    EXPECT_GT(face_points, 0);
    EXPECT_EQ(v.at("polys"), 12);
    EXPECT_EQ(v.at("cells_of_role").at("0"), 12);
    EXPECT_EQ(v.at("cells_of_role").at("3"), 2);
    EXPECT_EQ(v.at("cells_of_role").at("4"), 1);
    EXPECT_EQ(v.at("points"), 8 + face_points + particles + 3);
    EXPECT_EQ(v.at("verts"), face_points + particles + 3);
    const Json& drawn = v.at("positions").at("4").at(0);
    const Json expected = io::parse_json_text(read_file(scene)).at("probes").at("points").at(probe);
    EXPECT_EQ(drawn, expected);
    for (const Json& p : v.at("positions").at("2")) {
      double r2 = 0;
      for (int c = 0; c < 3; ++c) {
        const double x = p.at(c), y = drawn.at(c);
        EXPECT_GT(x, 0.0);
        EXPECT_LT(x, 4.0);
        r2 += (x - y) * (x - y);
      }
      EXPECT_LT(r2, 1.0);
    }
    const Json& normals = v.at("face_normals");
    const Json& positions = v.at("positions").at("1");
    ASSERT_EQ(normals.size(), positions.size());
    for (std::size_t i = 0; i < normals.size(); ++i) {
      int axis = 0, nonzero = 0;
      for (int c = 0; c < 3; ++c) {
        if (normals[i].at(c).get<double>() != 0.0) axis = c, ++nonzero;
      }
      ASSERT_EQ(nonzero, 1) << normals[i];
      const double n = normals[i].at(axis), at = positions[i].at(axis);
      EXPECT_EQ(std::abs(n), 1.0);
      EXPECT_EQ(at, n > 0 ? 4.0 : 0.0) << positions[i];
      EXPECT_GT(v.at("face_weights").at(i).get<double>(), 0.0);
    }
  }
}

TEST_F(SceneCli, APolygonWallWithSegmentProbesUnderDisorder) {
  const auto scene = dir_.write("wedge.json", R"({
    "wall": {"type": "polygon", "vertices": [[2, 1.2], [0, 0], [2, 0]]},
    "particles": {"R_over_dx": 10, "disorder": {"sigma": 0.2, "relative_to": "dx", "seed": 5}},
    "faces": {"R_over_dl": 4, "points_per_face": 2},
    "probes": {"segment": {"from": [0.4, 0.1], "to": [1.4, 0.3], "count": 3}}})");
  const auto costs = eval_costs(scene);
  ASSERT_EQ(costs.size(), 3u);
  for (std::size_t probe = 0; probe < 3; ++probe) {
    const auto svg = dir_.path() / "wedge.svg";
    const SceneRun run = run_sphbim(dir_, "scene " + quoted(scene) + " --probe " +
                                              std::to_string(probe) + " --svg " + quoted(svg));
    ASSERT_EQ(run.status, 0) << run.err;
    const std::string text = read_file(svg);
    const SceneCounts c = SceneCounts::of(text);
    EXPECT_EQ(static_cast<std::int64_t>(c.particles), costs[probe].first) << probe;
    EXPECT_EQ(static_cast<std::int64_t>(c.face_points_in), costs[probe].second) << probe;
    EXPECT_EQ(c.probes + c.selected, 3u);
    EXPECT_NE(text.find("wall: open polygon, 3 vertices"), std::string::npos);
  }
}

struct BadRun {
  std::string name;
  std::string args;      ///< after `sphbim scene`; OUT is a writable file, SCENE a scene file
  std::string scene;     ///< the scene file's text (empty: none written)
  std::string expected;  ///< in the message
};
void PrintTo(const BadRun& c, std::ostream* os) {
  *os << c.name;
}

class SceneCliBad : public SceneCli, public ::testing::WithParamInterface<BadRun> {};

std::string substitute(std::string args, const std::string& from, const std::string& to) {
  for (auto at = args.find(from); at != std::string::npos; at = args.find(from, at + to.size()))
    args.replace(at, from.size(), to);
  return args;
}

TEST_P(SceneCliBad, ExitsTwoNamingItAndWritesNothing) {
  const BadRun& c = GetParam();
  // A picture already there must survive a failed run untouched.
  const auto existing = dir_.write("existing.svg", "the old picture");
  std::string args = substitute(c.args, "OUT", quoted(existing));
  if (!c.scene.empty()) args = substitute(args, "SCENE", quoted(dir_.write("scene.json", c.scene)));
  const auto before = files();
  const SceneRun run = run_sphbim(dir_, "scene " + args);
  EXPECT_EQ(run.status, 2) << run.err;
  EXPECT_NE(run.err.find(c.expected), std::string::npos) << run.err;
  EXPECT_TRUE(run.out.empty()) << run.out;
  EXPECT_EQ(read_file(existing), "the old picture");
  EXPECT_EQ(files(), before);  // no temporary, no new file
}

INSTANTIATE_TEST_SUITE_P(
    Inputs, SceneCliBad,
    ::testing::Values(
        BadRun{"NoOutput", "", "", "--svg"},
        BadRun{"UnknownOption", "--svg OUT --colour red", "", "--colour"},
        BadRun{"MissingValue", "--svg", "", "--svg"},
        BadRun{"ProbeOutOfRange", "--svg OUT --probe 11", "", "--probe: probe 11 does not exist"},
        BadRun{"ProbeNegative", "--svg OUT --probe -1", "", "--probe"},
        BadRun{"ProbeNotANumber", "--svg OUT --probe two", "", "--probe"},
        BadRun{"RealizationOutOfRange", "--svg OUT --realization 1", "",
               "--realization: realization 1 does not exist"},
        BadRun{"RealizationNegative", "--svg OUT --realization -2", "", "--realization"},
        BadRun{"NotWritable", "--svg OUT --html /nonexistent-folder/scene.html", "",
               "--html: cannot write /nonexistent-folder/scene.html"},
        BadRun{"ADirectory", "--svg /tmp", "", "--svg: cannot write /tmp: is a directory"},
        BadRun{"UnknownKey", "SCENE --svg OUT", R"({"particles": {"R_over_dxx": 3}})",
               "particles.R_over_dxx: unknown key"},
        BadRun{"Malformed", "SCENE --svg OUT", R"({"particles": )", "malformed JSON"},
        BadRun{"ThreeDAsSvg", "SCENE --svg OUT", R"({"dimension": 3})",
               "--svg: draws 2D scenes; write a 3D scene with --vtk"},
        BadRun{"TwoDAsVtk", "SCENE --vtk OUT", R"({})", "--vtk: is for 3D scenes"},
        BadRun{"TooManyParticles", "SCENE --svg OUT", R"({"particles": {"R_over_dx": 1000}})",
               "particles.R_over_dx: needs about"},
        BadRun{"MissingScene", "/nonexistent-folder/scene.json --svg OUT", "",
               "/nonexistent-folder/scene.json: cannot read"}),
    [](const ::testing::TestParamInfo<BadRun>& param_info) { return param_info.param.name; });

// A folder without write permission: the temporary cannot be created there.
TEST_F(SceneCli, AReadOnlyFolderIsBadInput) {
  if (::geteuid() == 0) GTEST_SKIP() << "root writes anywhere";
  const auto folder = dir_.path() / "read-only";
  std::filesystem::create_directories(folder);
  ::chmod(folder.c_str(), 0555);
  const SceneRun run = run_sphbim(dir_, "scene --svg " + quoted(folder / "scene.svg"));
  ::chmod(folder.c_str(), 0755);
  EXPECT_EQ(run.status, 2) << run.err;
  EXPECT_NE(run.err.find("--svg: cannot write"), std::string::npos) << run.err;
  EXPECT_TRUE(std::filesystem::is_empty(folder));
}

TEST_F(SceneCli, HelpListsTheCommand) {
  const SceneRun run = run_sphbim(dir_, "--help");
  EXPECT_EQ(run.status, 0);
  EXPECT_NE(run.out.find("scene"), std::string::npos) << run.out;
  const SceneRun sub = run_sphbim(dir_, "scene --help");
  EXPECT_EQ(sub.status, 0);
  for (const char* option : {"--svg", "--html", "--probe", "--realization"})
    EXPECT_NE(sub.out.find(option), std::string::npos) << option;
}

}  // namespace
}  // namespace sphbim::test
