#pragma once
// Output files of `sphbim sweep`, chosen by extension. Each writes to a temporary file beside
// the target and renames it over the target in commit(), so a crash never leaves half a file.
// The `.db` writer (the service's SQLite schema) writes in place instead: SQLite's transactions
// keep that file whole. Adding a format is one class and one row in sweep_writers.cpp.

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli/sweep_runner.hpp"

namespace sphbim::cli {

/// A point's outcome as the writers take it, whichever process computed it: the result as
/// io::result_to_json gives it, or the reason the point failed. Text, so that `sphbim-mpi`'s
/// workers can send it to the writing rank as it is.
struct PointOutcome {
  std::string hash;                ///< io::point_hash of the point's scene
  std::optional<io::Json> result;  ///< io::result_to_json(scene, result); empty: failed
  std::string reason;              ///< why it failed
  double seconds = 0;              ///< the measured time of its discrete sums
};

/// The outcome of an evaluated point.
PointOutcome point_outcome(const Scene& scene, const SceneResult& result);

/// A point as its format writes it: the rows of a CSV, the line of a JSON file, the stored
/// result text of a .db. A pure function of the point and its outcome (PointRenderer), so that
/// `sphbim-mpi`'s workers render their points and the writing rank only appends the text.
struct RenderedPoint {
  std::int64_t index = 0;
  std::optional<std::string> reason;  ///< set: the point failed, with this reason
  std::string text;
  double seconds = 0;
};
using PointRenderer = std::function<RenderedPoint(const io::SweepPoint&, const PointOutcome&)>;

class SweepWriter : public SweepSink {
 public:
  /// add_rendered(render(point, point_outcome(scene, result))).
  void add(const io::SweepPoint& point, const Scene& scene, const SceneResult& result) final;
  /// The format's rendering of a point (make_point_renderer gives the same one without a file).
  virtual RenderedPoint render(const io::SweepPoint& point, const PointOutcome& outcome) const = 0;
  /// Records one rendered point. CSV and JSON take the points in point order; a failed point is
  /// a JSON entry {"index", "parameters", "hash", "error"} and no CSV row.
  virtual void add_rendered(const RenderedPoint& point) = 0;
  /// The indices still to compute, ascending, or none for all: an interrupted `.db` sweep of
  /// the same spec is resumed (store::SweepDatabaseWriter).
  virtual std::optional<std::vector<std::int64_t>> remaining() const { return std::nullopt; }
  /// Makes what was added so far durable where the format can (the `.db` file commits it).
  virtual void flush() {}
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

/// The renderer of `target`'s format, without opening anything. Throws io::InputError("--out")
/// for an unsupported extension.
PointRenderer make_point_renderer(const std::filesystem::path& target, const io::SweepSpec& spec);

/// ".csv, .json": for messages and --help.
std::string supported_sweep_extensions();

}  // namespace sphbim::cli
