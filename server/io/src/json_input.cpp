#include "io/json_input.hpp"

#include <string>
#include <unordered_set>
#include <vector>

namespace sphbim::io {
namespace {

/// Deepest nesting of [ and { outside strings, found without recursion, so that a hostile
/// document is refused before nlohmann's recursive parser sees it.
void check_depth(std::string_view text, int max_depth) {
  int depth = 0;
  bool in_string = false, escaped = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth) {
        throw InputError("", "nesting deeper than " + std::to_string(max_depth) +
                                 " levels at byte " + std::to_string(i + 1));
      }
    } else if (c == ']' || c == '}') {
      --depth;  // unbalanced brackets are left for the parser to report with a position
    }
  }
}

/// nlohmann's messages start with "[json.exception.parse_error.101] "; the user needs the rest.
std::string without_exception_tag(const std::string& what) {
  const auto end = what.find("] ");
  return what.starts_with("[json.exception.") && end != std::string::npos ? what.substr(end + 2)
                                                                          : what;
}

/// Refuses duplicate keys in an object: nlohmann would silently keep the last one.
class DuplicateKeyGuard {
 public:
  bool operator()(int /*depth*/, Json::parse_event_t event, Json& parsed) {
    if (event == Json::parse_event_t::object_start) {
      open_.emplace_back();
    } else if (event == Json::parse_event_t::object_end) {
      open_.pop_back();
    } else if (event == Json::parse_event_t::key && !open_.empty()) {
      auto key = parsed.get<std::string>();
      if (!open_.back().insert(key).second) {
        throw InputError("", "malformed JSON: duplicate key \"" + key + "\"");
      }
    }
    return true;
  }

 private:
  std::vector<std::unordered_set<std::string>> open_;
};

}  // namespace

Json parse_json_text(std::string_view text, const ParseLimits& limits) {
  if (text.size() > limits.max_bytes) {
    throw InputError("", "document of " + std::to_string(text.size()) +
                             " bytes exceeds the limit of " + std::to_string(limits.max_bytes));
  }
  check_depth(text, limits.max_depth);
  try {
    DuplicateKeyGuard guard;
    return Json::parse(text, std::ref(guard));
  } catch (const Json::exception& e) {
    throw InputError("", "malformed JSON: " + without_exception_tag(e.what()));
  }
}

}  // namespace sphbim::io
