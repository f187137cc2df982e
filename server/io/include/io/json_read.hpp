#pragma once
// Typed reads from parsed JSON for the codecs: every failure is an InputError naming the
// dotted key path ("particles.disorder.sigma", "probes.d_over_R[2]").

#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>

#include "io/json_input.hpp"

namespace sphbim::io {

/// A key the schema does not know. A separate type so that a sweep can tell a misspelled axis
/// key from a bad value.
class UnknownKeyError : public InputError {
 public:
  UnknownKeyError(std::string key, const std::string& known)
      : InputError(std::move(key), "unknown key (known here: " + known + ")") {}
};

/// "a.b" + "c" -> "a.b.c"; "" + "c" -> "c".
std::string join_key(std::string_view path, std::string_view key);
/// "a.b" + 2 -> "a.b[2]".
std::string index_key(std::string_view path, std::size_t index);

/// Typed reads of one value: each throws InputError(path, reason) when the value does not fit.
double read_number(const Json& value, const std::string& path);  ///< finite numbers only
std::int64_t read_integer(const Json& value, const std::string& path, std::int64_t min,
                          std::int64_t max);
std::uint64_t read_unsigned(const Json& value, const std::string& path);
std::string read_string(const Json& value, const std::string& path);
bool read_bool(const Json& value, const std::string& path);
const Json& read_array(const Json& value, const std::string& path);

/// An object whose keys are checked against the schema when it is opened: an unknown key
/// throws UnknownKeyError with its full path. Members are then read one by one, all optional.
class ObjectReader {
 public:
  ObjectReader(const Json& value, std::string path, std::initializer_list<std::string_view> keys);

  /// The member, or nullptr when it is absent.
  const Json* find(std::string_view key) const;
  std::string path_of(std::string_view key) const { return join_key(path_, key); }
  const std::string& path() const { return path_; }

  /// Calls read(value, path) when the member is present.
  template <class F>
  void optional(std::string_view key, F&& read) const {
    if (const Json* v = find(key)) read(*v, path_of(key));
  }

 private:
  const Json& value_;
  std::string path_;
};

}  // namespace sphbim::io
