#pragma once
// Output files of `sphbim sweep`, chosen by extension. Each writes to a temporary file beside
// the target and renames it over the target in commit(), so a crash never leaves half a file.
// The `.db` writer (the service's SQLite schema) writes in place instead: SQLite's transactions
// keep that file whole. Adding a format is one class and one row in sweep_writers.cpp.

#include <filesystem>
#include <memory>
#include <string>

#include "cli/sweep_runner.hpp"

namespace sphbim::cli {

class SweepWriter : public SweepSink {
 public:
  /// Finishes the file and moves it into place. Without commit() the target is untouched.
  virtual void commit() = 0;
};

/// What a writer may need besides the results.
struct SweepOutputContext {
  const io::Json& spec_json;  ///< the spec as the user wrote it
  const io::SweepSpec& spec;
};

/// The writer for `target`'s extension, its temporary file already open (so an unwritable
/// directory is refused before any work). Throws io::InputError("--out", ...) for an
/// unsupported extension or a file that cannot be created.
std::unique_ptr<SweepWriter> make_sweep_writer(const std::filesystem::path& target,
                                               const SweepOutputContext& context);

/// ".csv, .json": for messages and --help.
std::string supported_sweep_extensions();

}  // namespace sphbim::cli
