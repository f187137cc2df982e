#pragma once
// The subcommands of `sphbim`, one file each. A new subcommand (e.g. `bench`, in
// bench_command.cpp) adds one declaration here and one line in main.cpp's list.

#include "cli/cli_support.hpp"

namespace sphbim::cli {

Command add_table1_command(CLI::App& app);     ///< table1_command.cpp
Command add_eval_command(CLI::App& app);       ///< eval_command.cpp
Command add_sweep_command(CLI::App& app);      ///< sweep_command.cpp
Command add_report_command(CLI::App& app);     ///< report_command.cpp
Command add_stability_command(CLI::App& app);  ///< stability_command.cpp
Command add_scene_command(CLI::App& app);      ///< scene_command.cpp
Command add_mesh_command(CLI::App& app);       ///< mesh_command.cpp

}  // namespace sphbim::cli
