#include "cli/sweep_writers.hpp"

#include <array>

#include "cli/cli_support.hpp"
#include "io/result_table.hpp"
#include "io/scene_json.hpp"
#include "store/file_lock.hpp"
#include "store/points.hpp"
#include "store/sweep_database.hpp"

namespace sphbim::cli {
namespace {

namespace fs = std::filesystem;

RenderedPoint rendered_base(const io::SweepPoint& point, const PointOutcome& outcome) {
  RenderedPoint r;
  r.index = point.index;
  if (!outcome.result) r.reason = outcome.reason;
  r.seconds = outcome.seconds;
  return r;
}

/// One row per (point, probe): the axis keys, then the sweep's io::result_columns. A failed
/// point has no row.
class CsvRenderer {
 public:
  explicit CsvRenderer(const io::SweepSpec& spec) : shape_(io::result_shape(spec)) {
    for (const io::SweepAxis& axis : spec.axes) columns_.push_back(axis.key);
    const auto& results = io::result_columns(shape_);
    columns_.insert(columns_.end(), results.begin(), results.end());
  }
  std::string header() const { return io::csv_header(columns_); }
  RenderedPoint operator()(const io::SweepPoint& point, const PointOutcome& outcome) const {
    RenderedPoint r = rendered_base(point, outcome);
    if (!outcome.result) return r;
    for (const io::Json& row : io::flatten_result(point.parameters, *outcome.result, shape_)) {
      r.text += io::csv_row(columns_, row);
    }
    return r;
  }

 private:
  io::ResultShape shape_;
  std::vector<std::string> columns_;
};

/// {"index", "parameters", "hash", "result"} or, failed, {..., "error"}: one line of the file.
struct JsonRenderer {
  explicit JsonRenderer(const io::SweepSpec&) {}
  RenderedPoint operator()(const io::SweepPoint& point, const PointOutcome& outcome) const {
    RenderedPoint r = rendered_base(point, outcome);
    io::Json entry = {
        {"index", point.index}, {"parameters", point.parameters}, {"hash", outcome.hash}};
    if (outcome.result) {
      entry["result"] = *outcome.result;
    } else {
      entry["error"] = outcome.reason;
    }
    r.text = entry.dump();
    return r;
  }
};

/// The result as the database stores it: without its scene, which it holds once per hash. A
/// non-finite value fails the point, as the service fails it.
struct DatabaseRenderer {
  explicit DatabaseRenderer(const io::SweepSpec&) {}
  RenderedPoint operator()(const io::SweepPoint& point, const PointOutcome& outcome) const {
    RenderedPoint r = rendered_base(point, outcome);
    if (!outcome.result) return r;
    io::Json stored = *outcome.result;
    stored.erase("scene");
    if (auto where = store::find_non_finite(stored)) {
      r.reason = "non-finite value in the result at " + *where;
      return r;
    }
    r.text = stored.dump();
    return r;
  }
};

class CsvWriter final : public SweepWriter {
 public:
  CsvWriter(const fs::path& target, const SweepOutputContext& context)
      : file_(target, "--out"), render_(context.spec) {
    file_.out() << render_.header();
  }
  RenderedPoint render(const io::SweepPoint& point, const PointOutcome& outcome) const override {
    return render_(point, outcome);
  }
  void add_rendered(const RenderedPoint& point) override { file_.out() << point.text; }
  void commit() override { file_.commit(); }

 private:
  AtomicFile file_;
  CsvRenderer render_;
};

/// {"engine_version", "spec", "points": [{"index", "parameters", "hash", "result"}, ...]},
/// streamed one point per line.
class JsonWriter final : public SweepWriter {
 public:
  JsonWriter(const fs::path& target, const SweepOutputContext& context)
      : file_(target, "--out"), render_(context.spec) {
    file_.out() << "{\"engine_version\": " << io::Json(engine_version()).dump()
                << ",\n\"spec\": " << context.spec_json.dump() << ",\n\"points\": [";
  }
  RenderedPoint render(const io::SweepPoint& point, const PointOutcome& outcome) const override {
    return render_(point, outcome);
  }
  void add_rendered(const RenderedPoint& point) override {
    file_.out() << (first_ ? "\n" : ",\n") << point.text;
    first_ = false;
  }
  void commit() override {
    file_.out() << "\n]}\n";
    file_.commit();
  }

 private:
  AtomicFile file_;
  JsonRenderer render_;
  bool first_ = true;
};

/// The service's SQLite schema. Written in place, not renamed: SQLite's transactions already
/// keep the file whole, an interrupted sweep leaves its remaining points queued, for the same
/// command to resume (or `sphbim-server --db FILE` to finish), and an existing database whose
/// sweeps are finished gets one more sweep.
class DatabaseWriter final : public SweepWriter {
 public:
  DatabaseWriter(const fs::path& target, const SweepOutputContext& context)
      : writer_(open(target, context)), render_(context.spec) {}
  RenderedPoint render(const io::SweepPoint& point, const PointOutcome& outcome) const override {
    return render_(point, outcome);
  }
  void add_rendered(const RenderedPoint& point) override {
    if (point.reason) {
      writer_->add_failure(point.index, *point.reason);
    } else {
      writer_->add_text(point.index, point.text, point.seconds);
    }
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
  DatabaseRenderer render_;
};

template <class W>
std::unique_ptr<SweepWriter> make(const fs::path& target, const SweepOutputContext& context) {
  return std::make_unique<W>(target, context);
}

template <class R>
PointRenderer renderer(const io::SweepSpec& spec) {
  return R(spec);
}

struct Format {
  const char* extension;
  std::unique_ptr<SweepWriter> (*make)(const fs::path&, const SweepOutputContext&);
  PointRenderer (*renderer)(const io::SweepSpec&);
};

// The output formats. A new one is a renderer and a writer class above and a row here.
constexpr std::array kFormats = {
    Format{".csv", &make<CsvWriter>, &renderer<CsvRenderer>},
    Format{".json", &make<JsonWriter>, &renderer<JsonRenderer>},
    Format{".db", &make<DatabaseWriter>, &renderer<DatabaseRenderer>},
};

const Format* format_of(const fs::path& target) {
  for (const Format& format : kFormats) {
    if (target.extension() == format.extension) return &format;
  }
  return nullptr;
}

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
  add_rendered(render(point, point_outcome(scene, result)));
}

std::unique_ptr<SweepWriter> make_sweep_writer(const fs::path& target,
                                               const SweepOutputContext& context) {
  std::error_code ec;
  if (fs::is_directory(target, ec))
    throw io::InputError("--out", target.string() + " is a directory");
  if (const Format* format = format_of(target)) return format->make(target, context);
  throw io::InputError("--out", "unsupported extension \"" + target.extension().string() +
                                    "\" of " + target.string() +
                                    " (supported: " + supported_sweep_extensions() + ")");
}

PointRenderer make_point_renderer(const fs::path& target, const io::SweepSpec& spec) {
  if (const Format* format = format_of(target)) return format->renderer(spec);
  throw io::InputError("--out", "unsupported extension \"" + target.extension().string() +
                                    "\" of " + target.string());
}

std::string supported_sweep_extensions() {
  std::string list;
  for (const Format& format : kFormats)
    list += (list.empty() ? "" : ", ") + std::string(format.extension);
  return list;
}

}  // namespace sphbim::cli
