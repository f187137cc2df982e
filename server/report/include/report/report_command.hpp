#pragma once
// `sphbim report SWEEP.(json|csv|db) [--target E] [--json] [--html FILE]`: the report of a
// sweep's results. Without --json, a summary on standard output; with --json, the report
// document; with --html, also a static self-contained page.
//
// Registered by the CLI's main.cpp like every subcommand; its run function throws
// io::InputError for bad input, which run_guarded maps to exit status 2.

#include "cli/cli_support.hpp"

namespace sphbim::report {

cli::Command add_report_command(CLI::App& app);

}  // namespace sphbim::report
