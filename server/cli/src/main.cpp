// sphbim: the paper's Table I, single scene evaluation, parameter sweeps and their report, and
// the picture of a discretized scene.

#include <array>

#include "cli/commands.hpp"

int main(int argc, char** argv) {
  using namespace sphbim::cli;
  CLI::App app{"sphbim: SPH boundary-integral gradient errors at a planar wall"};
  app.require_subcommand(1);

  // 1. Every subcommand registers its options; add new ones (bench) to this list.
  const std::array commands = {add_table1_command(app),    add_eval_command(app),
                               add_sweep_command(app),     add_report_command(app),
                               add_stability_command(app), add_scene_command(app),
                               add_mesh_command(app)};

  // 2. A usage error is bad input too: status 2, after CLI11's message (help is status 0).
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int status = app.exit(e);
    return status == 0 ? kExitOk : kExitBadInput;
  }

  // 3. Run the chosen one, exceptions mapped to exit statuses.
  for (const Command& command : commands) {
    if (command.app->parsed()) return run_guarded(command.run);
  }
  return kExitBadInput;
}
