#pragma once
// Evaluates a scene; an exception becomes a test failure naming the scene, so one scene that
// the engine refuses does not hide the checks of the others.

#include <gtest/gtest.h>

#include <optional>
#include <string>

#include "sphbim/evaluator.hpp"

namespace sphbim::test {

inline std::optional<ProbeResult> evaluate_probe(Scene scene, Scalar d_over_R,
                                                 const std::string& what) {
  scene.probes = NormalProbes{{d_over_R}};
  try {
    return evaluate(scene).probes.at(0);
  } catch (const std::exception& e) {
    ADD_FAILURE() << what << ", d/R = " << d_over_R << ": evaluate threw: " << e.what();
    return std::nullopt;
  }
}

}  // namespace sphbim::test
