// sphbim table1 [--json] [--rdx 2,2.5,...] [--scene SCENE.json] [--rdl-min A --rdl-max B]: the
// paper's Table I beside our values, for the default scene or any scene of the paper's kind (e.g.
// with disorder, or in 3D, where the paper gives no values and its columns stay empty), or at a
// point probe of any wall (an edge or a corner of a mesh).

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>

#include "cli/cli_support.hpp"
#include "cli/commands.hpp"
#include "io/scene_json.hpp"
#include "sphbim/table1.hpp"

namespace sphbim::cli {
namespace {

struct Table1CommandOptions {
  bool json = false;
  std::vector<double> R_over_dx = {2.0, 2.5, 3.0, 3.5, 4.0};
  std::string scene_path;  ///< empty: the default scene
  /// The R/dl search interval. A mesh's faces are cut by its triangles' longest edges, not by R,
  /// so a coarse mesh face may need R/dl below 1.
  double R_over_dl_min = sphbim::Table1Options{}.R_over_dl_min;
  double R_over_dl_max = sphbim::Table1Options{}.R_over_dl_max;
};

/// The paper's row for R/dx; its table is 2D only, so a 3D scene has none.
std::optional<PaperTable1Entry> paper_entry(Scalar R_over_dx, int dimension) {
  if (dimension != 2) return std::nullopt;
  for (const PaperTable1Entry& entry : paper_table1()) {
    if (std::abs(entry.R_over_dx - R_over_dx) < 1e-9) return entry;
  }
  return std::nullopt;
}

io::Json rows_json(const std::vector<Table1Row>& rows, int dimension) {
  io::Json array = io::Json::array();
  for (const Table1Row& row : rows) {
    const auto paper = paper_entry(row.R_over_dx, dimension);
    array.push_back(
        {{"R_over_dx", row.R_over_dx},
         {"R_over_dl", row.R_over_dl},
         {"dl_over_dx", row.dl_over_dx},
         {"eps_dx", row.eps_dx},
         {"paper_R_over_dl", paper ? io::Json(paper->R_over_dl) : io::Json(nullptr)},
         {"paper_dl_over_dx", paper ? io::Json(paper->dl_over_dx) : io::Json(nullptr)}});
  }
  return array;
}

void print_table(const std::vector<Table1Row>& rows, double seconds, const std::string& scene,
                 int dimension) {
  std::printf("Table I: the R/dl where |eps_dl| = |eps_dx| at the wall (%s%s)\n\n",
              scene.empty() ? "default scene" : scene.c_str(),
              dimension == 3 ? ", 3D: the paper has no 3D values" : "");
  std::printf("%6s | %11s | %12s | %12s | %13s | %10s\n", "R/dx", "R/dl (ours)", "R/dl (paper)",
              "dl/dx (ours)", "dl/dx (paper)", "difference");
  std::printf("-------+-------------+--------------+--------------+---------------+-----------\n");
  for (const Table1Row& row : rows) {
    const auto paper = paper_entry(row.R_over_dx, dimension);
    char paper_rdl[32] = "-", paper_ratio[32] = "-", difference[32] = "-";
    if (paper) {
      std::snprintf(paper_rdl, sizeof paper_rdl, "%.2f", paper->R_over_dl);
      std::snprintf(paper_ratio, sizeof paper_ratio, "%.3f", paper->dl_over_dx);
      std::snprintf(difference, sizeof difference, "%+.4f", row.R_over_dl - paper->R_over_dl);
    }
    std::printf("%6.2f | %11.4f | %12s | %12.4f | %13s | %10s\n", row.R_over_dx, row.R_over_dl,
                paper_rdl, row.dl_over_dx, paper_ratio, difference);
  }
  std::printf("\n%zu rows in %.3f ms (difference = ours - paper, in R/dl)\n", rows.size(),
              1e3 * seconds);
}

int run_table1(const Table1CommandOptions& options) {
  for (const double x : options.R_over_dx) {
    if (!std::isfinite(x) || x <= 0) throw io::InputError("--rdx", "values must be positive");
  }
  if (!std::isfinite(options.R_over_dl_min) || !(options.R_over_dl_min > 0.0))
    throw io::InputError("--rdl-min", "must be positive and finite");
  if (!std::isfinite(options.R_over_dl_max) || !(options.R_over_dl_max > options.R_over_dl_min))
    throw io::InputError("--rdl-max", "must be finite and above --rdl-min");
  sphbim::Table1Options search;
  search.R_over_dl_min = options.R_over_dl_min;
  search.R_over_dl_max = options.R_over_dl_max;
  // The base scene's R/dx and probes are replaced by the solver; the rest (kernel, field,
  // lattice placement, disorder, faces offset) is the user's.
  const Scene base = options.scene_path.empty()
                         ? Scene{}
                         : io::scene_from_json(io::parse_json_text(read_input(options.scene_path)));
  const auto start = std::chrono::steady_clock::now();
  const auto rows = solve_table1(base, options.R_over_dx, search);
  const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
  if (options.json) {
    std::cout << rows_json(rows, base.dimension).dump(2) << '\n';
  } else {
    print_table(rows, elapsed.count(), options.scene_path, base.dimension);
  }
  return kExitOk;
}

}  // namespace

Command add_table1_command(CLI::App& app) {
  auto options = std::make_shared<Table1CommandOptions>();
  CLI::App* sub = app.add_subcommand("table1", "Reproduce the paper's Table I (R/dx -> R/dl)");
  sub->add_flag("--json", options->json, "Print a JSON array instead of a table");
  sub->add_option("--rdx", options->R_over_dx, "R/dx values, comma separated")
      ->delimiter(',')
      ->capture_default_str();
  sub->add_option("--scene", options->scene_path,
                  "Base scene (JSON file or -): its kernel, field, lattice, disorder and faces; "
                  "on a wall other than the plane, its first probe");
  sub->add_option("--rdl-min", options->R_over_dl_min,
                  "Smallest R/dl searched (the coarsest faces)")
      ->capture_default_str();
  sub->add_option("--rdl-max", options->R_over_dl_max, "Largest R/dl searched")
      ->capture_default_str();
  return {sub, [options] { return run_table1(*options); }};
}

}  // namespace sphbim::cli
