#pragma once
// Parse at the edge: JSON text and values become engine structs here, and only here.
// Every error names the key path the user wrote (e.g. "particles.disorder.sigma").

#include <cstddef>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <string_view>

namespace sphbim::io {

using Json = nlohmann::json;

/// Bad input: malformed JSON, an unknown key, a wrong type, a non-finite or out-of-range value.
/// `key` is the dotted path of the offending entry ("" for the document itself).
class InputError : public std::invalid_argument {
 public:
  InputError(std::string key, const std::string& message)
      : std::invalid_argument(key.empty() ? message : key + ": " + message), key_(std::move(key)) {}
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

struct ParseLimits {
  std::size_t max_bytes = 8u << 20;  ///< refuse larger documents before parsing
  int max_depth = 32;                ///< refuse deeper nesting before parsing (nlohmann recurses)
};

/// Parses JSON text after checking size and nesting depth without recursion. NaN and Inf
/// cannot be written in JSON; the literal words are refused as malformed.
Json parse_json_text(std::string_view text, const ParseLimits& limits = {});

}  // namespace sphbim::io
