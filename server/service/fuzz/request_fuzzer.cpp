// Fuzzes the decoding of a sweep submission, the text every POST /v1/sweeps body goes
// through, and the mapping of its errors to statuses: any input must end either decoded or
// as a 4xx problem. A crash, a sanitizer report or a 5xx is a finding.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "service/api.hpp"
#include "service/submission.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const sphbim::service::SubmissionLimits limits = [] {
    sphbim::service::SubmissionLimits l;
    l.max_points = 256;
    l.parse.max_bytes = 1 << 16;
    return l;
  }();
  const std::string_view body(reinterpret_cast<const char*>(data), size);
  httplib::Response res;
  try {
    sphbim::service::decode_submission(body, limits);
    return 0;
  } catch (...) {
    sphbim::service::write_exception(res, std::current_exception());
  }
  if (res.status < 400 || res.status >= 500) __builtin_trap();
  return 0;
}
