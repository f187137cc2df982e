#pragma once
// Runs the real sphbim-server as a child process on a free loopback port (--port 0; the
// port is read from the first line of its standard output). Used by the reliability tests
// and by sphbim-loadtest.

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace sphbim::service::tools {

struct ServerProcessOptions {
  std::string binary;
  std::string db;
  std::vector<std::string> args;  ///< extra arguments, e.g. {"--workers", "2"}
  std::vector<std::pair<std::string, std::string>> env;  ///< added to the environment
  std::string log;  ///< standard error goes here (appended); empty: inherited
  std::chrono::milliseconds start_deadline{15000};
};

class ServerProcess {
 public:
  /// Starts the server and waits for its "listening" line; throws if it does not come.
  explicit ServerProcess(ServerProcessOptions options);
  ~ServerProcess();
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  int port() const { return port_; }
  pid_t pid() const { return pid_; }
  std::string url() const { return "http://127.0.0.1:" + std::to_string(port_); }

  /// SIGKILL, then reaps the child.
  void kill9();
  /// Sends `signal` and waits up to `deadline` for the exit. Returns the exit status, or
  /// nullopt if the process did not exit normally in time (it is then killed).
  std::optional<int> stop(int signal, std::chrono::milliseconds deadline);

 private:
  pid_t pid_ = -1;
  int port_ = 0;
};

}  // namespace sphbim::service::tools
