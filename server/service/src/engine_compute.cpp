#include "service/engine_compute.hpp"

#include <limits>
#include <memory>
#include <stdexcept>
#include <thread>

#include "io/scene_json.hpp"
#include "io/sweep_spec.hpp"
#include "sphbim/evaluator.hpp"

namespace sphbim::service {

namespace {

bool starts_with_any(const std::string& hash, const std::vector<std::string>& prefixes) {
  for (const std::string& p : prefixes) {
    if (hash.starts_with(p)) return true;
  }
  return false;
}

}  // namespace

TestFaults parse_test_faults(const std::string& text) {
  TestFaults faults;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string entry = text.substr(start, comma - start);
    start = comma + 1;
    const std::size_t colon = entry.find(':');
    if (colon == std::string::npos || colon + 1 == entry.size()) {
      throw std::invalid_argument("SPHBIM_TEST_FAULTS: bad entry \"" + entry + "\"");
    }
    const std::string kind = entry.substr(0, colon);
    const std::string value = entry.substr(colon + 1);
    if (kind == "throw") {
      faults.throw_prefixes.push_back(value);
    } else if (kind == "nan") {
      faults.nan_prefixes.push_back(value);
    } else if (kind == "delay_ms") {
      faults.delay = std::chrono::milliseconds(std::stol(value));
    } else {
      throw std::invalid_argument("SPHBIM_TEST_FAULTS: unknown fault \"" + kind + "\"");
    }
  }
  return faults;
}

namespace {

/// The texts of the points of the sweep a worker computes now (the claims of a batch come
/// oldest sweep first, so one cached sweep is enough).
struct SweepTexts {
  std::int64_t sweep_id = -1;
  std::optional<io::PointTexts> texts;
  std::string scene, parameters;  // scratch, reused from point to point
};

/// The claim's scene: from the sweep's spec when it gives the claim's text exactly (equal
/// canonical texts are equal scenes), else parsed from the text, which is what is stored.
Scene scene_of(const store::Claim& point, SweepTexts& sweep, const SpecSource& spec_of,
               const Limits& limits) {
  if (spec_of && point.sweep_id != sweep.sweep_id) {
    sweep.sweep_id = point.sweep_id;
    sweep.texts.reset();
    try {
      if (const auto spec = spec_of(point.sweep_id)) {
        sweep.texts = io::PointTexts::make(io::sweep_from_json(Json::parse(*spec)), limits);
      }
    } catch (const std::exception&) {
      // A spec this build cannot expand: every point of the sweep is parsed from its text.
    }
  }
  Scene scene;
  if (sweep.texts && sweep.texts->write(point.index, sweep.scene, sweep.parameters, &scene) &&
      sweep.scene == point.scene) {
    return scene;
  }
  return io::scene_from_json(Json::parse(point.scene), limits);
}

}  // namespace

ComputeFactory engine_compute_factory(const Limits& limits, TestFaults faults, TimingOptions timing,
                                      SpecSource spec_of) {
  return [limits, faults, timing, spec_of] {
    EvaluatorOptions options;
    options.limits = limits;
    options.timing = timing;
    auto evaluator = std::make_shared<Evaluator>(options);
    auto sweep = std::make_shared<SweepTexts>();
    return [evaluator, sweep, limits, faults, spec_of](const store::Claim& point) {
      const Scene scene = scene_of(point, *sweep, spec_of, limits);
      if (faults.any()) {
        std::this_thread::sleep_for(faults.delay);
        const std::string hash = io::point_hash(scene);
        if (starts_with_any(hash, faults.throw_prefixes)) {
          throw std::runtime_error("test fault: refused point " + hash.substr(0, 12));
        }
        if (starts_with_any(hash, faults.nan_prefixes)) {
          Json result = io::stored_result_to_json(scene, evaluator->evaluate(scene));
          result["test_fault"] = std::numeric_limits<double>::quiet_NaN();
          return result;
        }
      }
      return io::stored_result_to_json(scene, evaluator->evaluate(scene));
    };
  };
}

}  // namespace sphbim::service
