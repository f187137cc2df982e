// The stability catalogue (sphbim/verification/stability.hpp): every case passes, and the runner
// reports a failing or throwing case as a failure rather than hiding it.
#include "sphbim/verification/stability.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace sphbim::test {
namespace {

using verification::ExpectationKind;
using verification::run_stability_case;
using verification::stability_catalogue;
using verification::StabilityCase;
using verification::StabilityOutcome;
using verification::StabilityResult;

std::vector<std::string> case_names() {
  std::vector<std::string> names;
  for (const StabilityCase& c : stability_catalogue()) names.push_back(c.name);
  return names;
}

const StabilityCase& find_case(const std::string& name) {
  for (const StabilityCase& c : stability_catalogue())
    if (c.name == name) return c;
  throw std::logic_error("no case " + name);
}

class StabilityCatalogue : public ::testing::TestWithParam<std::string> {};

TEST_P(StabilityCatalogue, CasePasses) {
  const StabilityResult r = run_stability_case(find_case(GetParam()));
  EXPECT_TRUE(r.outcome.passed) << r.name << "\n  expected: " << r.expectation
                                << "\n  observed: " << r.outcome.observed;
  EXPECT_FALSE(r.outcome.observed.empty());
}

INSTANTIATE_TEST_SUITE_P(Cases, StabilityCatalogue, ::testing::ValuesIn(case_names()),
                         [](const ::testing::TestParamInfo<std::string>& param) {
                           std::string n = param.param;
                           for (char& ch : n)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return n;
                         });

TEST(StabilityCatalogueShape, NamesAreUniqueAndEveryKindAndGroupAppears) {
  std::set<std::string> names, groups;
  std::set<ExpectationKind> kinds;
  for (const StabilityCase& c : stability_catalogue()) {
    EXPECT_TRUE(names.insert(c.name).second) << "duplicate " << c.name;
    EXPECT_FALSE(c.expectation.empty()) << c.name;
    EXPECT_TRUE(c.run) << c.name;
    groups.insert(c.group);
    kinds.insert(c.kind);
  }
  EXPECT_EQ(kinds.size(), 4u);
  for (const char* g :
       {"stiff", "ratios", "probes", "lengths", "round-off", "refusal", "3d", "walls", "walls3d"})
    EXPECT_EQ(groups.count(g), 1u) << g;
}

TEST(StabilityCatalogueShape, AFailingOrThrowingCaseIsReportedAsFailed) {
  const StabilityCase fails{"fails", "test", ExpectationKind::bound, "never", [] {
                              return StabilityOutcome{false, "1 > 0"};
                            }};
  const StabilityCase throws{
      "throws", "test", ExpectationKind::value, "never",
      []() -> StabilityOutcome { throw NumericalError("did not converge"); }};
  EXPECT_FALSE(run_stability_case(fails).outcome.passed);
  const StabilityResult r = run_stability_case(throws);
  EXPECT_FALSE(r.outcome.passed);
  EXPECT_NE(r.outcome.observed.find("did not converge"), std::string::npos) << r.outcome.observed;
}

}  // namespace
}  // namespace sphbim::test
