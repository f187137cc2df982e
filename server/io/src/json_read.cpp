#include "io/json_read.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sphbim::io {

std::string join_key(std::string_view path, std::string_view key) {
  std::string joined(path);
  if (!joined.empty()) joined += '.';
  joined += key;
  return joined;
}

std::string index_key(std::string_view path, std::size_t index) {
  return std::string(path) + "[" + std::to_string(index) + "]";
}

double read_number(const Json& value, const std::string& path) {
  if (!value.is_number()) throw InputError(path, "expected a number");
  const double x = value.get<double>();
  // Parsed text cannot hold NaN or Inf, but a Json built in code (the service) can.
  if (!std::isfinite(x)) throw InputError(path, "must be a finite number");
  return x;
}

std::int64_t read_integer(const Json& value, const std::string& path, std::int64_t min,
                          std::int64_t max) {
  const std::string range = " in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  if (!value.is_number()) throw InputError(path, "expected an integer");
  if (value.is_number_unsigned()) {
    const auto u = value.get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(max) || static_cast<std::int64_t>(u) < min) {
      throw InputError(path, "must be" + range);
    }
    return static_cast<std::int64_t>(u);
  }
  if (value.is_number_integer()) {
    const auto i = value.get<std::int64_t>();
    if (i < min || i > max) throw InputError(path, "must be" + range);
    return i;
  }
  // A float with an integral value (3.0, as a linspace axis produces) is accepted.
  const double x = value.get<double>();
  if (!std::isfinite(x) || x != std::floor(x)) throw InputError(path, "expected an integer");
  if (x < static_cast<double>(min) || x > static_cast<double>(max)) {
    throw InputError(path, "must be" + range);
  }
  return static_cast<std::int64_t>(x);
}

std::uint64_t read_unsigned(const Json& value, const std::string& path) {
  if (value.is_number_unsigned()) return value.get<std::uint64_t>();
  if (value.is_number_integer()) throw InputError(path, "must be a non-negative integer");
  // Integral floats up to 2^53, where every integer is still exact.
  constexpr double exact_limit = 9007199254740992.0;
  if (value.is_number_float()) {
    const double x = value.get<double>();
    if (std::isfinite(x) && x == std::floor(x) && x >= 0 && x <= exact_limit) {
      return static_cast<std::uint64_t>(x);
    }
  }
  throw InputError(path, "expected a non-negative integer");
}

std::string read_string(const Json& value, const std::string& path) {
  if (!value.is_string()) throw InputError(path, "expected a string");
  return value.get<std::string>();
}

bool read_bool(const Json& value, const std::string& path) {
  if (!value.is_boolean()) throw InputError(path, "expected true or false");
  return value.get<bool>();
}

const Json& read_array(const Json& value, const std::string& path) {
  if (!value.is_array()) throw InputError(path, "expected an array");
  return value;
}

ObjectReader::ObjectReader(const Json& value, std::string path,
                           std::initializer_list<std::string_view> keys)
    : value_(value), path_(std::move(path)) {
  if (!value_.is_object()) throw InputError(path_, "expected an object");
  for (const auto& item : value_.items()) {
    if (std::find(keys.begin(), keys.end(), item.key()) == keys.end()) {
      std::string known;
      for (const auto k : keys) known += (known.empty() ? "" : ", ") + std::string(k);
      throw UnknownKeyError(join_key(path_, item.key()), known);
    }
  }
}

const Json* ObjectReader::find(std::string_view key) const {
  const auto it = value_.find(key);
  return it == value_.end() ? nullptr : &*it;
}

}  // namespace sphbim::io
