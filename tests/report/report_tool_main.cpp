// sphbim-report: the `report` subcommand alone, for the tests until the CLI registers it
// (the same add_report_command, the same exit statuses as `sphbim report`).

#include "report/report_command.hpp"

int main(int argc, char** argv) {
  CLI::App app{"sphbim-report: sphbim's report subcommand, standalone"};
  app.require_subcommand(1);
  const sphbim::cli::Command report = sphbim::report::add_report_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    return report.run();
  } catch (const sphbim::io::InputError& e) {
    std::cerr << "sphbim: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "sphbim: " << e.what() << '\n';
    return 1;
  }
}
