// Every curl command of README.md, run in order with the real curl against the real server:
// a README example that does not work fails here. The address in the examples is replaced
// by the test server's.

#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>

#include "server_harness.hpp"

namespace sphbim::service::testing {
namespace {

/// The shell commands of the README's ```sh blocks that start with curl, continuation lines
/// joined.
std::vector<std::string> readme_curl_commands() {
  std::ifstream readme(SPHBIM_README);
  EXPECT_TRUE(readme) << SPHBIM_README;
  std::vector<std::string> commands;
  std::string line, command;
  bool in_shell = false;
  bool quoted = false;
  while (std::getline(readme, line)) {
    if (line.rfind("```", 0) == 0) {
      in_shell = !in_shell && (line == "```sh" || line == "```bash" || line == "```shell");
      continue;
    }
    if (!in_shell) continue;
    // The line without its comment, and whether it leaves a single quote open (a JSON body
    // over several lines).
    std::string kept;
    for (std::size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (c == '\'') quoted = !quoted;
      if (!quoted && c == '#' && (i == 0 || line[i - 1] == ' ')) break;
      kept += c;
    }
    while (!quoted && !kept.empty() && kept.back() == ' ') kept.pop_back();
    const bool backslash = !quoted && !kept.empty() && kept.back() == '\\';
    command += backslash ? kept.substr(0, kept.size() - 1) : kept;
    if (backslash) continue;
    if (quoted) {
      command += '\n';
      continue;
    }
    if (command.rfind("curl ", 0) == 0) commands.push_back(command);
    command.clear();
  }
  return commands;
}

struct CurlRun {
  int exit_status = -1;
  int http_status = 0;
  std::string output;
};

CurlRun run_curl(const std::string& command, const std::string& folder) {
  const std::string status_file = folder + "/http_status";
  // The status goes to standard error (curl's %{stderr}), so that an example that writes its
  // body to a file or a pipe keeps its meaning.
  const std::string line = "cd '" + folder + "' && curl --write-out '%{stderr}@@%{http_code}\\n'" +
                           command.substr(4) + " 2>'" + status_file + "'";
  CurlRun r;
  FILE* pipe = ::popen(line.c_str(), "r");
  if (pipe == nullptr) return r;
  char buffer[4096];
  while (const std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe))
    r.output.append(buffer, n);
  const int status = ::pclose(pipe);
  r.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ostringstream in;
  in << std::ifstream(status_file).rdbuf();
  const std::string text = in.str();
  if (const auto at = text.rfind("@@"); at != std::string::npos)
    r.http_status = std::atoi(text.c_str() + at + 2);
  return r;
}

TEST(Readme, EveryCurlExampleWorksAgainstTheRealServer) {
  const auto commands = readme_curl_commands();
  // The service section has a submission, reads, a filter, and the bodiless POSTs.
  ASSERT_GE(commands.size(), 6u);
  bool bodiless_post = false;
  ServerHarness h("readme.db");
  h.start();
  const std::regex address(R"((localhost|127\.0\.0\.1):[0-9]+)");
  const std::string here = "127.0.0.1:" + std::to_string(h.process().port());
  for (const std::string& example : commands) {
    const std::string command = std::regex_replace(example, address, here);
    const CurlRun r = run_curl(command, h.dir().path().string());
    EXPECT_EQ(r.exit_status, 0) << example << "\n" << r.output;
    EXPECT_GE(r.http_status, 200) << example << "\n" << r.output;
    EXPECT_LT(r.http_status, 300) << example << "\n" << r.output;
    bodiless_post = bodiless_post || (command.find("-X POST") != std::string::npos &&
                                      command.find(" -d ") == std::string::npos);
    // The examples read sweep 1: let it finish before the reads that follow its submission.
    if (command.find("-X POST") != std::string::npos &&
        command.find("/v1/sweeps ") != std::string::npos) {
      ASSERT_TRUE(eventually([&] { return h.terminal(1); })) << example;
    }
  }
  EXPECT_TRUE(bodiless_post) << "the README shows no POST without a body";
}

}  // namespace
}  // namespace sphbim::service::testing
