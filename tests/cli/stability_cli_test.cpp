// `sphbim stability --json`, run as a user would: it parses, names every case of the engine's
// catalogue once, every case passes, and the exit status says so.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <set>

#include "io/json_input.hpp"
#include "test_support.hpp"

namespace sphbim::test {
namespace {

struct CliRun {
  int status = -1;
  std::string out, err;
};

CliRun run_stability(const TempDir& dir, const std::string& args) {
  const auto out = dir.path() / "stdout.txt", err = dir.path() / "stderr.txt";
  const std::string command = std::string("'") + SPHBIM_BINARY + "' stability " + args + " >'" +
                              out.string() + "' 2>'" + err.string() + "'";
  const int raw = std::system(command.c_str());
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, read_file(out), read_file(err)};
}

TEST(StabilityCli, JsonParsesAndEveryCasePasses) {
  TempDir dir;
  const CliRun run = run_stability(dir, "--json");
  ASSERT_EQ(run.status, 0) << run.err << run.out;
  const io::Json doc = io::parse_json_text(run.out);
  ASSERT_TRUE(doc.at("cases").is_array());
  const auto& cases = doc.at("cases");
  EXPECT_GE(cases.size(), 20u);
  EXPECT_EQ(doc.at("total").get<std::size_t>(), cases.size());
  EXPECT_EQ(doc.at("passed").get<std::size_t>(), cases.size());
  std::set<std::string> names, kinds;
  for (const io::Json& c : cases) {
    EXPECT_TRUE(c.at("passed").get<bool>()) << c.dump();
    EXPECT_FALSE(c.at("observed").get<std::string>().empty()) << c.dump();
    EXPECT_FALSE(c.at("expectation").get<std::string>().empty()) << c.dump();
    EXPECT_TRUE(names.insert(c.at("name").get<std::string>()).second) << c.dump();
    kinds.insert(c.at("kind").get<std::string>());
  }
  EXPECT_EQ(kinds, (std::set<std::string>{"value", "bound", "order", "refusal"}));
}

TEST(StabilityCli, OneCaseAsATableAndAnUnknownCaseIsBadInput) {
  TempDir dir;
  const CliRun one = run_stability(dir, "--case R_over_dl_0.1_no_face");
  EXPECT_EQ(one.status, 0) << one.err;
  EXPECT_NE(one.out.find("R_over_dl_0.1_no_face"), std::string::npos) << one.out;
  EXPECT_NE(one.out.find("1 of 1 cases pass"), std::string::npos) << one.out;
  const CliRun unknown = run_stability(dir, "--case no_such_case");
  EXPECT_EQ(unknown.status, 2);
  EXPECT_NE(unknown.err.find("no_such_case"), std::string::npos) << unknown.err;
}

}  // namespace
}  // namespace sphbim::test
