// timed_sweep SPEC.json OUT.json [MIN_SECONDS]: a sweep like `sphbim sweep --out OUT.json`,
// each discrete sum timed by repetition (default 2e-4 s, minimum kept), for the report.

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>

#include "timed_sweep.hpp"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: timed_sweep SPEC.json OUT.json [MIN_SECONDS]\n";
    return 2;
  }
  std::ifstream in(argv[1]);
  std::stringstream text;
  text << in.rdbuf();
  const double min_seconds = argc > 3 ? std::atof(argv[3]) : 2e-4;
  try {
    const auto document = sphbim::test::timed_sweep(sphbim::io::parse_json_text(text.str()),
                                                    sphbim::test::report_timing(min_seconds));
    std::ofstream(argv[2]) << document.dump() << '\n';
  } catch (const std::exception& e) {
    std::cerr << "timed_sweep: " << e.what() << '\n';
    return 2;
  }
  return 0;
}
