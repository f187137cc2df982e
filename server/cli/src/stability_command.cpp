// sphbim stability [--json] [--case NAME]: the verification catalogue (stiff fields,
// extreme ratios, long sums, probes at the wall and at the edge of the support, huge and tiny
// lengths, refusals), case by case: expectation, observation, pass or fail. Exit status 0 only
// if every case run passes.

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "sphbim/verification/stability.hpp"

namespace sphbim::cli {
namespace {

using verification::stability_catalogue;
using verification::StabilityCase;
using verification::StabilityResult;

struct StabilityOptions {
  bool json = false;
  std::vector<std::string> cases;  ///< empty: every case
};

io::Json results_json(const std::vector<StabilityResult>& results) {
  io::Json cases = io::Json::array();
  std::size_t passed = 0;
  for (const StabilityResult& r : results) {
    passed += r.outcome.passed ? 1 : 0;
    cases.push_back({{"name", r.name},
                     {"group", r.group},
                     {"kind", to_string(r.kind)},
                     {"expectation", r.expectation},
                     {"observed", r.outcome.observed},
                     {"passed", r.outcome.passed},
                     {"seconds", r.seconds}});
  }
  return {{"cases", cases}, {"passed", passed}, {"total", results.size()}};
}

void print_table(const std::vector<StabilityResult>& results, double seconds) {
  std::size_t passed = 0;
  for (const StabilityResult& r : results) {
    passed += r.outcome.passed ? 1 : 0;
    std::printf("%-4s %-30s %-8s %s\n     expected: %s\n     observed: %s\n",
                r.outcome.passed ? "ok" : "FAIL", r.name.c_str(), to_string(r.kind),
                r.group.c_str(), r.expectation.c_str(), r.outcome.observed.c_str());
  }
  std::printf("\n%zu of %zu cases pass (%.2f s)\n", passed, results.size(), seconds);
}

int run_stability(const StabilityOptions& options) {
  // 1. The cases asked for (an unknown name is bad input, before any work).
  std::vector<const StabilityCase*> chosen;
  for (const StabilityCase& c : stability_catalogue()) {
    if (options.cases.empty()) chosen.push_back(&c);
  }
  for (const std::string& name : options.cases) {
    const StabilityCase* found = nullptr;
    for (const StabilityCase& c : stability_catalogue())
      if (c.name == name) found = &c;
    if (!found) throw io::InputError("--case", "no stability case named \"" + name + "\"");
    chosen.push_back(found);
  }
  // 2. Run and print.
  const auto start = std::chrono::steady_clock::now();
  std::vector<StabilityResult> results;
  for (const StabilityCase* c : chosen) results.push_back(run_stability_case(*c));
  const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
  if (options.json) {
    std::cout << results_json(results).dump(2) << '\n';
  } else {
    print_table(results, elapsed.count());
  }
  for (const StabilityResult& r : results)
    if (!r.outcome.passed) return kExitNumerical;
  return kExitOk;
}

}  // namespace

Command add_stability_command(CLI::App& app) {
  auto options = std::make_shared<StabilityOptions>();
  CLI::App* sub = app.add_subcommand(
      "stability", "Run the stability catalogue: stiff fields, extreme ratios, refusals");
  sub->add_flag("--json", options->json, "Print a JSON document instead of a table");
  sub->add_option("--case", options->cases, "Run only the named case (repeatable)");
  return {sub, [options] { return run_stability(*options); }};
}

}  // namespace sphbim::cli
