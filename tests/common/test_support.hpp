#pragma once
// Shared by the edge tests: one tolerance helper, a real temporary folder per test, and the
// InputError a piece of code throws.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../common/temp_dir.hpp"
#include "io/json_input.hpp"

namespace sphbim::test {

/// Values computed by a few flops (linspace, logspace): a handful of ulps.
inline constexpr double kFewUlps = 1e-15;

/// |actual - expected| <= abs_tol + rel_tol |expected|.
inline ::testing::AssertionResult near(double actual, double expected, double abs_tol,
                                       double rel_tol) {
  const double bound = abs_tol + rel_tol * std::abs(expected);
  if (std::abs(actual - expected) <= bound) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << actual << " differs from " << expected << " by "
                                       << std::abs(actual - expected) << " > " << bound;
}

using test_support::TempDir;

inline std::string read_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// The io::InputError that `f` throws (fails the test if none).
template <class F>
io::InputError error_of(F&& f) {
  try {
    f();
  } catch (const io::InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError thrown";
  return io::InputError("<none>", "");
}

}  // namespace sphbim::test
