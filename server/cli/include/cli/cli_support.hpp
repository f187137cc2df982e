#pragma once
// What every subcommand shares: exit statuses, the mapping of exceptions to them, reading the
// input document, writing an output file whole or not at all, and the resource limits a user
// may raise.

#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "io/json_input.hpp"
#include "sphbim/scene.hpp"

namespace sphbim::cli {

/// Exit statuses of `sphbim`.
enum ExitStatus : int {
  kExitOk = 0,
  kExitFailure = 1,     ///< an unexpected error (a bug, or the output could not be written)
  kExitBadInput = 2,    ///< malformed or refused input, a bad option; nothing was computed
  kExitNumerical = 3,   ///< the engine could not reach its promised accuracy
  kExitSomeFailed = 4,  ///< sphbim-mpi: written whole, but some points failed (with reasons)
};

/// A subcommand's work, run after the command line parsed.
using CommandRun = std::function<int()>;

/// Every subcommand registers itself with one function of this shape (see main.cpp).
struct Command {
  CLI::App* app = nullptr;
  CommandRun run;
};

/// Runs `run`, turning exceptions into a one-line message on stderr and an exit status:
/// io::InputError and sphbim::InvalidScene -> 2, sphbim::NumericalError -> 3, anything else -> 1.
int run_guarded(const CommandRun& run);

/// The text of `path`, or of standard input for "-". A missing or unreadable file, or one
/// above the size limit, is an InputError naming the path.
std::string read_input(const std::string& path, const io::ParseLimits& limits = {});

/// An output written under a temporary name beside its target and renamed over it by commit():
/// readers see the old file or the new one, never half of one, and a run that fails or is
/// refused leaves no temporary behind.
class AtomicFile {
 public:
  /// Opens the temporary file. A target that is a directory or cannot be written is an
  /// InputError naming `option` and the target.
  AtomicFile(std::filesystem::path target, std::string option);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();

  std::ofstream& out() { return out_; }
  /// Ends the writing; throws std::runtime_error if any of it failed. commit() calls it, and a
  /// caller with several files calls it on each before committing any.
  void close();
  /// close(), then the rename.
  void commit();

 private:
  std::filesystem::path target_, temporary_;
  std::string option_;
  std::ofstream out_;
  bool committed_ = false;
};

/// --max-particles and friends, added to a subcommand; the values land in `limits`.
void add_limit_options(CLI::App& app, Limits& limits);

/// The cores this process may run on (sched_getaffinity), or hardware_concurrency, at least 1.
int available_cores();

/// --threads N (default: available_cores()); 0, a negative N or one above kMaxThreads is a
/// usage error naming it.
inline constexpr int kMaxThreads = 1024;
void add_threads_option(CLI::App& app, int& threads, const std::string& description);

}  // namespace sphbim::cli
