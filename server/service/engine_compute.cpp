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

ComputeFactory engine_compute_factory(const Limits& limits, TestFaults faults,
                                      TimingOptions timing) {
  return [limits, faults, timing] {
    EvaluatorOptions options;
    options.limits = limits;
    options.timing = timing;
    auto evaluator = std::make_shared<Evaluator>(options);
    return [evaluator, limits, faults](const Json& scene_json) {
      const Scene scene = io::scene_from_json(scene_json, limits);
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
