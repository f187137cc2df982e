// The picture of a discretized scene (report/scene_svg.hpp): it is well-formed XML (parsed by
// Python's expat-based ElementTree), it draws exactly the discretization's particles, faces,
// face points, probes and support, it is self-contained, and the HTML page holds the same SVG.

#include "report/scene_svg.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "svg_counts.hpp"
#include "test_support.hpp"

namespace sphbim::report {
namespace {

using Json = nlohmann::json;
using test_support::count_elements;
using test_support::SceneCounts;

/// The elements of an SVG file counted by tag and class by a real XML parser; null when it is
/// not well-formed XML.
Json parsed_counts(const std::filesystem::path& file) {
  const std::string script =
      "import sys, json, xml.etree.ElementTree as ET\n"
      "root = ET.parse(sys.argv[1]).getroot()\n"
      "counts = {}\n"
      "for e in root.iter():\n"
      "    if e.get('class') is not None:\n"
      "        key = e.tag.split('}')[-1] + '.' + e.get('class')\n"
      "        counts[key] = counts.get(key, 0) + 1\n"
      "print(json.dumps({'root': root.tag, 'counts': counts}))\n";
  const auto script_file = file.parent_path() / "count.py";
  {
    std::ofstream out(script_file);
    out << script;
  }
  const std::string command =
      std::string(SPHBIM_PYTHON3) + " '" + script_file.string() + "' '" + file.string() + "' 2>&1";
  std::string out;
  FILE* pipe = ::popen(command.c_str(), "r");
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) out.append(buffer, n);
  const int status = ::pclose(pipe);
  if (status != 0) {
    ADD_FAILURE() << "not well-formed XML: " << out;
    return nullptr;
  }
  return Json::parse(out);
}

std::size_t parsed(const Json& counts, const std::string& key) {
  return counts.at("counts").value(key, std::size_t{0});
}

Scene polygon_scene() {
  Scene s;
  s.wall = PolygonSpec{{Vec2(0.0, 2.0), Vec2(0.0, 0.0), Vec2(2.0, 0.0)}, false, FluidSide::inside};
  s.particles.R_over_dx = 8;
  s.particles.disorder = {0.1, SigmaRelativeTo::dx, 4, 3};
  s.faces.R_over_dl = 3;
  s.faces.points_per_face = 2;
  s.probes = PointProbes{{Vec3(0.3, 0.2, 0), Vec3(0.6, 0.4, 0), Vec3(0.9, 0.6, 0)}};
  return s;
}

struct Drawn {
  std::string name;
  Scene scene;
  std::size_t probe;
  int realization;
};

void PrintTo(const Drawn& c, std::ostream* os) {
  *os << c.name;
}

class ScenePicture : public ::testing::TestWithParam<Drawn> {};

TEST_P(ScenePicture, ParsesAndDrawsExactlyTheDiscretization) {
  if (std::string(SPHBIM_PYTHON3).empty()) GTEST_SKIP() << "python3 is not installed";
  const Drawn& c = GetParam();
  const SceneDiscretization d = discretize(c.scene, c.probe, c.realization);
  const std::string svg = scene_svg(c.scene, d);
  test::TempDir dir;
  const auto file = dir.write("scene.svg", svg);
  const Json counts = parsed_counts(file);
  ASSERT_TRUE(counts.is_object());
  EXPECT_EQ(counts.at("root"), "{http://www.w3.org/2000/svg}svg");

  // What the discretization holds, drawn once each, by the parser's count and the text's.
  const std::size_t in = static_cast<std::size_t>(d.face_points_in_support());
  const std::size_t out = d.face_points.size() - in;
  const SceneCounts text = SceneCounts::of(svg);
  const std::vector<std::tuple<std::string, std::size_t, std::size_t>> expected = {
      {"circle.particle", d.particles.size(), text.particles},
      {"circle.face-point in-support", in, text.face_points_in},
      {"circle.face-point outside", out, text.face_points_out},
      {"line.face", d.faces.size(), text.faces},
      {"line.face-end", 2 * d.faces.size(), text.face_ends},
      {"line.normal", in, text.normals},
      {"circle.probe", d.probes.size() - 1, text.probes},
      {"circle.probe selected", 1, text.selected},
      {"circle.support", 1, text.support},
      {"path.wall", 1, 1},
      {"path.wall-hatch", 1, 1},
  };
  for (const auto& [key, n, by_text] : expected) {
    EXPECT_EQ(parsed(counts, key), n) << key;
    EXPECT_EQ(by_text, n) << key;
  }
  EXPECT_GT(d.particles.size(), 0u);
  EXPECT_GT(in, 0u);
  // Self-contained: no script, no link to anything but its own definitions.
  EXPECT_EQ(svg.find("<script"), std::string::npos);
  EXPECT_EQ(svg.find("href"), std::string::npos);
  EXPECT_EQ(svg.find("http://", svg.find("xmlns") + 40), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(Scenes, ScenePicture,
                         ::testing::Values(Drawn{"fig1_wall", fig1_scene(), 0, 0},
                                           Drawn{"fig1_inside", fig1_scene(), 7, 0},
                                           Drawn{"polygon", polygon_scene(), 1, 2}),
                         [](const auto& param_info) { return param_info.param.name; });

// The defaults are the paper's Fig. 1: R/dx = 3, R/dl = 1.5, delta = 0.05 R, probes every R/10
// on the normal segment of length R; the legend says so.
TEST(ScenePictureFig1, TheConfigurationAndItsLegend) {
  const Scene s = fig1_scene();
  EXPECT_EQ(s.particles.R_over_dx, 3);
  EXPECT_EQ(s.faces.R_over_dl, 1.5);
  EXPECT_EQ(s.particles.disorder.sigma, 0.05);
  EXPECT_EQ(s.particles.disorder.relative_to, SigmaRelativeTo::R);
  EXPECT_EQ(s.particles.disorder.realizations, 1);
  ASSERT_TRUE(std::holds_alternative<NormalProbes>(s.probes));
  const auto& d_over_R = std::get<NormalProbes>(s.probes).d_over_R;
  ASSERT_EQ(d_over_R.size(), 11u);
  for (std::size_t p = 0; p < d_over_R.size(); ++p)
    EXPECT_NEAR(d_over_R[p], 0.1 * static_cast<double>(p), 1e-15);
  const SceneDiscretization d = discretize(s, 0, 0);
  const std::string svg = scene_svg(s, d);
  for (const std::string& text :
       {std::string("R/dx = 3, R/dl = 1.5, 1 point per face"),
        std::string("disorder δ = σ/R = 0.05: realization 0 of 1"),
        std::string("probe 0 of 11 at (0, 0), d/R = 0"), std::string("wall: the plane x = 0"),
        "particles in the support: " + std::to_string(d.particles.size()),
        "face points in the support: " + std::to_string(d.face_points_in_support())}) {
    EXPECT_NE(svg.find(text), std::string::npos) << text;
  }
  // The probe segment of the plane is drawn, from the wall to d = R.
  EXPECT_EQ(count_elements(svg, "line", "probe-line"), 1u);
}

TEST(ScenePictureHtml, HoldsTheSameSvg) {
  const Scene s = fig1_scene();
  const SceneDiscretization d = discretize(s, 3, 0);
  const std::string svg = scene_svg(s, d);
  const std::string html = scene_html(s, d, "a <title> & more");
  EXPECT_EQ(html.rfind("<!doctype html>", 0), 0u);
  EXPECT_NE(html.find("<h1>a &lt;title&gt; &amp; more</h1>"), std::string::npos);
  const std::string body = svg.substr(svg.find("<svg"));
  EXPECT_NE(html.find(body), std::string::npos);
  EXPECT_EQ(html.find("<?xml"), std::string::npos);
}

}  // namespace
}  // namespace sphbim::report
