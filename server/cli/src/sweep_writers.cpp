#include "cli/sweep_writers.hpp"

#include <array>

#include "cli/cli_support.hpp"
#include "io/result_table.hpp"
#include "io/scene_json.hpp"
#include "store/file_lock.hpp"
#include "store/sweep_database.hpp"

namespace sphbim::cli {
namespace {

namespace fs = std::filesystem;

/// One row per (point, probe): the axis keys, then the sweep's io::result_columns.
class CsvWriter final : public SweepWriter {
 public:
  CsvWriter(const fs::path& target, const SweepOutputContext& context)
      : file_(target, "--out"), shape_(io::result_shape(context.spec)) {
    for (const io::SweepAxis& axis : context.spec.axes) columns_.push_back(axis.key);
    const auto& results = io::result_columns(shape_);
    columns_.insert(columns_.end(), results.begin(), results.end());
    file_.out() << io::csv_header(columns_);
  }
  void add_outcome(const io::SweepPoint& point, const PointOutcome& outcome) override {
    if (!outcome.result) return;
    for (const io::Json& row : io::flatten_result(point.parameters, *outcome.result, shape_)) {
      file_.out() << io::csv_row(columns_, row);
    }
  }
  void commit() override { file_.commit(); }

 private:
  AtomicFile file_;
  io::ResultShape shape_;
  std::vector<std::string> columns_;
};

/// {"engine_version", "spec", "points": [{"index", "parameters", "hash", "result"}, ...]},
/// streamed one point per line.
class JsonWriter final : public SweepWriter {
 public:
  JsonWriter(const fs::path& target, const SweepOutputContext& context) : file_(target, "--out") {
    file_.out() << "{\"engine_version\": " << io::Json(engine_version()).dump()
                << ",\n\"spec\": " << context.spec_json.dump() << ",\n\"points\": [";
  }
  void add_outcome(const io::SweepPoint& point, const PointOutcome& outcome) override {
    io::Json entry = {
        {"index", point.index}, {"parameters", point.parameters}, {"hash", outcome.hash}};
    if (outcome.result) {
      entry["result"] = *outcome.result;
    } else {
      entry["error"] = outcome.reason;
    }
    file_.out() << (first_ ? "\n" : ",\n") << entry.dump();
    first_ = false;
  }
  void commit() override {
    file_.out() << "\n]}\n";
    file_.commit();
  }

 private:
  AtomicFile file_;
  bool first_ = true;
};

/// The service's SQLite schema. Written in place, not renamed: SQLite's transactions already
/// keep the file whole, an interrupted sweep leaves its remaining points queued for
/// `sphbim-server --db FILE` to finish, and an existing database gets one more sweep.
class DatabaseWriter final : public SweepWriter {
 public:
  DatabaseWriter(const fs::path& target, const SweepOutputContext& context)
      : writer_(open(target, context)) {}
  void add_outcome(const io::SweepPoint& point, const PointOutcome& outcome) override {
    if (!outcome.result) {
      writer_->add_failure(point.index, outcome.reason);
      return;
    }
    io::Json stored = *outcome.result;  // the database holds the scene once per hash
    stored.erase("scene");
    writer_->add_json(point.index, stored, outcome.seconds);
  }
  std::optional<std::vector<std::int64_t>> remaining() const override {
    return writer_->remaining();
  }
  void flush() override { writer_->finish(); }
  void commit() override { writer_->finish(); }

 private:
  static std::unique_ptr<store::SweepDatabaseWriter> open(const fs::path& target,
                                                          const SweepOutputContext& context) {
    try {
      return std::make_unique<store::SweepDatabaseWriter>(target.string(), context.spec_json,
                                                          context.spec);
    } catch (const store::DatabaseInUse& e) {
      throw io::InputError("--out", e.what());
    } catch (const store::SpecMismatch& e) {
      throw io::InputError("--out", target.string() + " " + e.what());
    }
  }

  std::unique_ptr<store::SweepDatabaseWriter> writer_;
};

template <class W>
std::unique_ptr<SweepWriter> make(const fs::path& target, const SweepOutputContext& context) {
  return std::make_unique<W>(target, context);
}

struct Format {
  const char* extension;
  std::unique_ptr<SweepWriter> (*make)(const fs::path&, const SweepOutputContext&);
};

// The output formats. A new one is a writer class above and a row here.
constexpr std::array kFormats = {
    Format{".csv", &make<CsvWriter>},
    Format{".json", &make<JsonWriter>},
    Format{".db", &make<DatabaseWriter>},
};

}  // namespace

PointOutcome point_outcome(const Scene& scene, const SceneResult& result) {
  PointOutcome outcome;
  outcome.hash = io::point_hash(scene);
  outcome.result = io::result_to_json(scene, result);
  for (const ProbeResult& probe : result.probes) {
    outcome.seconds += probe.cost.fluid_seconds + probe.cost.boundary_seconds;
  }
  return outcome;
}

void SweepWriter::add(const io::SweepPoint& point, const Scene& scene, const SceneResult& result) {
  add_outcome(point, point_outcome(scene, result));
}

std::unique_ptr<SweepWriter> make_sweep_writer(const fs::path& target,
                                               const SweepOutputContext& context) {
  std::error_code ec;
  if (fs::is_directory(target, ec))
    throw io::InputError("--out", target.string() + " is a directory");
  const std::string extension = target.extension().string();
  for (const Format& format : kFormats) {
    if (extension == format.extension) return format.make(target, context);
  }
  throw io::InputError("--out", "unsupported extension \"" + extension + "\" of " +
                                    target.string() +
                                    " (supported: " + supported_sweep_extensions() + ")");
}

std::string supported_sweep_extensions() {
  std::string list;
  for (const Format& format : kFormats)
    list += (list.empty() ? "" : ", ") + std::string(format.extension);
  return list;
}

}  // namespace sphbim::cli
