// `sphbim scene [SCENE.json|-] --svg FILE | --html FILE | --vtk FILE [--probe K]
// [--realization N]`: the discretized scene about one probe as a picture (the paper's Fig. 1
// without a scene): the wall, its faces and their quadrature points, the particles in the
// support, the support circle, the probes; a 3D scene as a VTK file for ParaView. Bad input is an
// InputError naming the option or key (exit status 2); the files are written under a temporary name
// and renamed, all of them only once every one is written.

#include <algorithm>
#include <iostream>
#include <memory>
#include <optional>

#include "cli/cli_support.hpp"
#include "cli/commands.hpp"
#include "io/scene_json.hpp"
#include "report/scene_svg.hpp"
#include "report/scene_vtk.hpp"
#include "sphbim/discretization.hpp"

namespace sphbim::cli {
namespace {

struct SceneOptions {
  std::string scene_path;  ///< empty: Fig. 1's configuration
  std::string svg_path, html_path, vtk_path;
  std::size_t probe = 0;
  int realization = 0;
};

/// An index option: digits only, so "-1" is refused as it was written, not wrapped around.
const CLI::Validator kIndex(
    [](std::string& text) {
      const bool digits =
          !text.empty() && text.size() <= 9 &&
          std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
      return digits ? std::string() : "must be an integer from 0 to 999999999, not " + text;
    },
    "INDEX");

Scene read_scene(const SceneOptions& o, const Limits& limits) {
  if (o.scene_path.empty()) return report::fig1_scene();
  return io::scene_from_json(io::parse_json_text(read_input(o.scene_path)), limits);
}

int run_scene(const SceneOptions& o) {
  // 1. The scene, the probe and the realization: every refusal before any work.
  if (o.svg_path.empty() && o.html_path.empty() && o.vtk_path.empty())
    throw io::InputError("--svg", "give --svg FILE or --html FILE (or both), or --vtk FILE");
  Limits limits;
  limits.max_particles = report::kMaxDrawnParticles;
  const Scene scene = read_scene(o, limits);
  if (scene.dimension == 3 && !(o.svg_path.empty() && o.html_path.empty()))
    throw io::InputError(o.svg_path.empty() ? "--html" : "--svg",
                         "draws 2D scenes; write a 3D scene with --vtk FILE (.vtp, for ParaView)");
  if (scene.dimension == 2 && !o.vtk_path.empty())
    throw io::InputError("--vtk", "is for 3D scenes; draw a 2D scene with --svg or --html");
  const std::size_t probes = probe_count(scene);
  if (o.probe >= probes)
    throw io::InputError("--probe", "probe " + std::to_string(o.probe) + " does not exist: the " +
                                        "scene has " + std::to_string(probes) + " probes (0 to " +
                                        std::to_string(probes - 1) + ")");
  const int realizations = realization_count(scene);
  if (o.realization >= realizations)
    throw io::InputError("--realization", "realization " + std::to_string(o.realization) +
                                              " does not exist: the scene evaluates " +
                                              std::to_string(realizations) + " (0 to " +
                                              std::to_string(realizations - 1) + ")");
  // 2. The discretization, by the engine's own generators, and its pictures.
  const SceneDiscretization d = discretize(scene, o.probe, o.realization, limits);
  const std::string title = "sphbim scene: " +
                            (o.scene_path.empty()  ? std::string("Fig. 1's configuration")
                             : o.scene_path == "-" ? std::string("standard input")
                                                   : o.scene_path) +
                            ", probe " + std::to_string(o.probe);
  // 3. Every file written, then every one renamed: none is left half written.
  std::vector<std::unique_ptr<AtomicFile>> files;
  if (!o.svg_path.empty()) {
    files.push_back(std::make_unique<AtomicFile>(o.svg_path, "--svg"));
    files.back()->out() << report::scene_svg(scene, d);
    files.back()->close();
  }
  if (!o.html_path.empty()) {
    files.push_back(std::make_unique<AtomicFile>(o.html_path, "--html"));
    files.back()->out() << report::scene_html(scene, d, title);
    files.back()->close();
  }
  if (!o.vtk_path.empty()) {
    files.push_back(std::make_unique<AtomicFile>(o.vtk_path, "--vtk"));
    files.back()->out() << report::scene_vtp(d);
    files.back()->close();
  }
  for (const auto& f : files) f->commit();
  std::cerr << "sphbim: scene: probe " << o.probe << " of " << probes << ", realization "
            << o.realization << " of " << realizations << ": " << d.particles.size()
            << " particles, ";
  if (d.dimension == 2) std::cerr << d.faces.size() << " faces, ";
  std::cerr << d.face_points_in_support() << " of " << d.face_points.size()
            << " face points in the support\n";
  return kExitOk;
}

}  // namespace

Command add_scene_command(CLI::App& app) {
  auto o = std::make_shared<SceneOptions>();
  CLI::App* sub = app.add_subcommand(
      "scene", "Draw the discretized scene about a probe (default: the paper's Fig. 1)");
  sub->add_option("scene", o->scene_path,
                  "Scene JSON file, or - for standard input (default: Fig. 1's configuration, "
                  "R/dx = 3, R/dl = 1.5, delta = 0.05, probes every R/10 up to d = R)");
  sub->add_option("--svg", o->svg_path, "Write the picture as an SVG file");
  sub->add_option("--html", o->html_path, "Write the picture inside a minimal HTML page");
  sub->add_option("--vtk", o->vtk_path,
                  "Write a 3D scene as a VTK PolyData file (.vtp) for ParaView: the wall, the face "
                  "points with normals and weights, the particles and the probes");
  sub->add_option("--probe", o->probe, "The probe whose support is drawn (0-based)")
      ->check(kIndex)
      ->capture_default_str();
  sub->add_option("--realization", o->realization,
                  "The realization of the disorder drawn (0-based)")
      ->check(kIndex)
      ->capture_default_str();
  return {sub, [o] { return run_scene(*o); }};
}

}  // namespace sphbim::cli
