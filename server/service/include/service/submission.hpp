#pragma once
// Decoding of a sweep submission (the body of POST /v1/sweeps and /v1/sweeps:validate): the
// sweep spec `sphbim sweep` takes, plus an optional top-level "force": true. Parse at the
// edge: size and depth are capped before parsing, every point's scene is parsed, validated,
// made canonical and hashed here, so a bad point refuses the whole sweep before anything is
// stored. Throws io::InputError naming the offending key.

#include <cstdint>
#include <string_view>
#include <vector>

#include "io/json_input.hpp"
#include "io/sweep_spec.hpp"
#include "store/points.hpp"
#include "store/store.hpp"

namespace sphbim::service {

struct SubmissionLimits {
  io::ParseLimits parse;
  /// Points per sweep; the server default is lower than the codec's so that one request
  /// cannot hold the writer for long.
  std::int64_t max_points = 100'000;
  Limits scene;
};

struct PointSample {
  std::int64_t index = 0;
  std::string hash;
  io::Json parameters;
};

struct DecodedSubmission {
  store::NewSweep sweep;  ///< ready for Store::create_sweep (idempotency key not set)
  std::vector<PointSample> sample;
};

/// Decodes and checks a body. `sample_size` points are also returned for the dry run.
DecodedSubmission decode_submission(std::string_view body, const SubmissionLimits& limits,
                                    std::size_t sample_size = 10);

}  // namespace sphbim::service
