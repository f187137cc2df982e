#include "io/sweep_spec.hpp"

// libmd's SHA-256: a small library whose loading costs a process nothing measurable, where
// libcrypto's relocations took several milliseconds of every `sphbim eval`.
#include <sha2.h>
#include <sys/types.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>

#include "io/json_read.hpp"
#include "io/scene_json.hpp"
#include "sphbim/evaluator.hpp"

namespace sphbim::io {
namespace {

/// The reason of an InputError without its key, to re-key it under the spec's paths.
std::string reason_of(const InputError& e) {
  const std::string what = e.what();
  return e.key().empty() ? what : what.substr(e.key().size() + 2);
}

std::vector<std::string> split_key(const std::string& key) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t dot = key.find('.', start);
    parts.push_back(key.substr(start, dot - start));
    if (dot == std::string::npos) return parts;
    start = dot + 1;
  }
}

/// `scene` with `value` at the dotted `key`, creating the objects on the way. Throws
/// InputError("", ...) when an entry on the way is not an object.
void set_dotted(Json& scene, const std::string& key, const Json& value) {
  Json* node = &scene;
  const auto parts = split_key(key);
  std::string walked;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    walked = join_key(walked, parts[i]);
    Json& child = (*node)[parts[i]];
    if (child.is_null()) child = Json::object();
    if (!child.is_object()) throw InputError("", walked + " is not an object");
    node = &child;
  }
  (*node)[parts.back()] = value;
}

/// Evenly spaced values; the last one is `stop` exactly (a single value is `start`).
std::vector<double> linspace(double start, double stop, std::int64_t count) {
  std::vector<double> values(static_cast<std::size_t>(count));
  const double step = count > 1 ? (stop - start) / static_cast<double>(count - 1) : 0.0;
  for (std::int64_t i = 0; i < count; ++i) {
    values[static_cast<std::size_t>(i)] =
        i == count - 1 && count > 1 ? stop : start + step * static_cast<double>(i);
  }
  return values;
}

struct Progression {
  double start = 0, stop_or_ratio = 0;
  std::int64_t count = 0;
};

Progression read_progression(const Json& value, const std::string& path, const char* second,
                             std::int64_t max_count) {
  const ObjectReader r(value, path, {"start", second, "count"});
  Progression p;
  for (const char* key : {"start", second, "count"}) {
    if (r.find(key) == nullptr) throw InputError(r.path_of(key), "is required");
  }
  p.start = read_number(*r.find("start"), r.path_of("start"));
  p.stop_or_ratio = read_number(*r.find(second), r.path_of(second));
  p.count = read_integer(*r.find("count"), r.path_of("count"), 1, max_count);
  return p;
}

std::vector<Json> finite_values(const std::vector<double>& values, const std::string& path) {
  std::vector<Json> out;
  out.reserve(values.size());
  for (const double v : values) {
    if (!std::isfinite(v)) throw InputError(path, "produces a value that overflows");
    out.emplace_back(v);
  }
  return out;
}

std::vector<Json> axis_values(const ObjectReader& r, const std::string& generator,
                              std::int64_t max_count) {
  const std::string path = r.path_of(generator);
  const Json& spec = *r.find(generator);
  if (generator == "list") {
    const Json& list = read_array(spec, path);
    if (list.empty()) throw InputError(path, "needs at least one value");
    if (list.size() > static_cast<std::size_t>(max_count)) {
      throw InputError(path, "has more values than the limit of " + std::to_string(max_count));
    }
    return {list.begin(), list.end()};
  }
  if (generator == "geometric") {
    const Progression p = read_progression(spec, path, "ratio", max_count);
    std::vector<double> values;
    for (std::int64_t k = 0; k < p.count; ++k) {
      values.push_back(p.start * std::pow(p.stop_or_ratio, static_cast<double>(k)));
    }
    return finite_values(values, path);
  }
  const Progression p = read_progression(spec, path, "stop", max_count);
  std::vector<double> values = linspace(p.start, p.stop_or_ratio, p.count);
  if (generator == "logspace") {
    for (double& v : values) v = std::pow(10.0, v);
  }
  return finite_values(values, path);
}

SweepAxis read_axis(const Json& value, const std::string& path, std::int64_t max_count) {
  const ObjectReader r(value, path, {"key", "list", "linspace", "logspace", "geometric"});
  SweepAxis axis;
  const Json* key = r.find("key");
  if (key == nullptr) throw InputError(r.path_of("key"), "is required");
  axis.key = read_string(*key, r.path_of("key"));
  for (const auto& part : split_key(axis.key)) {
    if (part.empty()) {
      throw InputError(r.path_of("key"), "expected a dotted scene key such as particles.R_over_dx");
    }
  }
  std::vector<std::string> generators;
  for (const char* g : {"list", "linspace", "logspace", "geometric"}) {
    if (r.find(g) != nullptr) generators.emplace_back(g);
  }
  if (generators.size() != 1) {
    throw InputError(path, "needs exactly one of list, linspace, logspace, geometric");
  }
  axis.values = axis_values(r, generators.front(), max_count);
  return axis;
}

Combine read_combine(const Json& value, const std::string& path) {
  const std::string name = read_string(value, path);
  if (name == "product") return Combine::product;
  if (name == "zip") return Combine::zip;
  throw InputError(path, "unknown value \"" + name + "\" (known: product, zip)");
}

bool is_prefix_key(const std::string& prefix, const std::string& key) {
  return key == prefix || key.starts_with(prefix + ".");
}

void check_axis_keys_distinct(const SweepSpec& spec) {
  for (std::size_t i = 0; i < spec.axes.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      const auto &a = spec.axes[j].key, &b = spec.axes[i].key;
      if (is_prefix_key(a, b) || is_prefix_key(b, a)) {
        throw InputError(
            index_key("axes", i) + ".key",
            "\"" + b + "\" overlaps axes[" + std::to_string(j) + "].key \"" + a + "\"");
      }
    }
  }
}

/// Points before expansion, refused above the limit without overflowing.
std::int64_t checked_point_count(const SweepSpec& spec, const SweepLimits& limits) {
  if (spec.combine == Combine::zip) {
    for (std::size_t i = 1; i < spec.axes.size(); ++i) {
      if (spec.axes[i].values.size() != spec.axes[0].values.size()) {
        throw InputError(index_key("axes", i), "has " + std::to_string(spec.axes[i].values.size()) +
                                                   " values but axes[0] has " +
                                                   std::to_string(spec.axes[0].values.size()) +
                                                   "; zipped axes need equal lengths");
      }
    }
  }
  const std::int64_t count = point_count(spec);
  if (count > limits.max_points) {
    throw InputError(
        "axes", "the sweep has " +
                    (count == std::numeric_limits<std::int64_t>::max() ? std::string("too many")
                                                                       : std::to_string(count)) +
                    " points, above the limit of " + std::to_string(limits.max_points));
  }
  return count;
}

/// An axis key must name an entry of the canonical base scene, which holds every key.
void check_axis_key(const Json& canonical_base, const SweepAxis& axis, std::size_t i) {
  const Json* node = &canonical_base;
  std::string walked;
  for (const std::string& part : split_key(axis.key)) {
    if (!node->is_object()) {
      throw InputError(index_key("axes", i) + ".key",
                       "\"" + axis.key + "\" is not a scene key (" + walked + " is not an object)");
    }
    const auto it = node->find(part);
    if (it == node->end()) {
      throw InputError(index_key("axes", i) + ".key", "\"" + axis.key + "\" is not a scene key");
    }
    walked = join_key(walked, part);
    node = &*it;
  }
}

/// Every value of every axis, set alone into the base, must give a valid scene; a key the
/// scene does not know is reported on the axis key, a bad value on the axis.
void check_axis_values(const Json& base, const SweepAxis& axis, std::size_t i) {
  const std::string where = index_key("axes", i);
  for (const Json& value : axis.values) {
    Json scene = base;
    try {
      set_dotted(scene, axis.key, value);
      scene_from_json(scene);
    } catch (const InputError& e) {
      if (e.key().empty()) throw InputError(where + ".key", reason_of(e));
      if (dynamic_cast<const UnknownKeyError*>(&e) && is_prefix_key(e.key(), axis.key)) {
        throw InputError(where + ".key",
                         "\"" + axis.key + "\" is not a scene key (" + e.what() + ")");
      }
      throw InputError(where, "value " + value.dump() + " for " + axis.key + ": " + e.what());
    }
  }
}

}  // namespace

SweepSpec sweep_from_json(const Json& j, const SweepLimits& limits) {
  const ObjectReader r(j, "", {"base", "axes", "combine"});
  SweepSpec spec;
  r.optional("base", [&](const Json& v, const std::string& k) {
    if (!v.is_object()) throw InputError(k, "expected an object");
    spec.base = v;
  });
  r.optional("combine",
             [&](const Json& v, const std::string& k) { spec.combine = read_combine(v, k); });
  r.optional("axes", [&](const Json& v, const std::string& k) {
    const Json& axes = read_array(v, k);
    for (std::size_t i = 0; i < axes.size(); ++i) {
      spec.axes.push_back(read_axis(axes[i], index_key(k, i), limits.max_points));
    }
  });
  check_axis_keys_distinct(spec);
  checked_point_count(spec, limits);
  Json canonical_base;
  try {
    canonical_base = scene_to_json(scene_from_json(spec.base));
  } catch (const InputError& e) {
    throw InputError(join_key("base", e.key()), reason_of(e));
  }
  for (std::size_t i = 0; i < spec.axes.size(); ++i) {
    check_axis_key(canonical_base, spec.axes[i], i);
    check_axis_values(spec.base, spec.axes[i], i);
  }
  scene_of_point(point_at(spec, 0));
  return spec;
}

std::int64_t point_count(const SweepSpec& spec) {
  if (spec.axes.empty()) return 1;
  if (spec.combine == Combine::zip) return static_cast<std::int64_t>(spec.axes[0].values.size());
  constexpr std::int64_t saturated = std::numeric_limits<std::int64_t>::max();
  std::int64_t count = 1;
  for (const SweepAxis& axis : spec.axes) {
    const auto n = static_cast<std::int64_t>(axis.values.size());
    if (n == 0) return 0;
    if (count > saturated / n) return saturated;  // saturate instead of overflowing
    count *= n;
  }
  return count;
}

SweepPoint point_at(const SweepSpec& spec, std::int64_t index) {
  SweepPoint point;
  point.index = index;
  point.scene = spec.base;
  // Mixed radix, the last axis the fastest digit; a zip uses the same index on every axis.
  std::int64_t rest = index;
  for (std::size_t a = spec.axes.size(); a-- > 0;) {
    const SweepAxis& axis = spec.axes[a];
    const auto n = static_cast<std::int64_t>(axis.values.size());
    const std::int64_t digit = spec.combine == Combine::zip ? index : rest % n;
    rest /= n;
    const Json& value = axis.values[static_cast<std::size_t>(digit)];
    point.parameters[axis.key] = value;
    set_dotted(point.scene, axis.key, value);
  }
  return point;
}

/// Whether some point of `spec` satisfies `holds`, checked on the sweep of the axes whose key
/// leads to one of `keys` alone: it meets every combination of those values the whole one does.
template <class Holds>
bool some_point(const SweepSpec& spec, std::initializer_list<const char*> keys, Holds&& holds) {
  SweepSpec reduced{.base = spec.base, .axes = {}, .combine = spec.combine};
  for (const SweepAxis& axis : spec.axes) {
    for (const char* key : keys) {
      if (is_prefix_key(axis.key, key)) {
        reduced.axes.push_back(axis);
        break;
      }
    }
  }
  const std::int64_t count = point_count(reduced);
  for (std::int64_t i = 0; i < count; ++i)
    if (holds(point_at(reduced, i).scene)) return true;
  return false;
}

ResultShape result_shape(const SweepSpec& spec) {
  auto number_at = [](const Json& scene, std::initializer_list<const char*> path, double fallback) {
    const Json* node = &scene;
    for (const char* part : path) {
      if (!node->is_object() || !node->contains(part)) return fallback;
      node = &(*node)[part];
    }
    return node->is_number() ? node->get<double>() : fallback;
  };
  ResultShape shape;
  shape.statistics =
      some_point(spec, {"particles.disorder.sigma", "particles.disorder.realizations"},
                 [&](const Json& scene) {
                   return number_at(scene, {"particles", "disorder", "sigma"}, 0) > 0 &&
                          number_at(scene, {"particles", "disorder", "realizations"}, 1) > 1;
                 });
  shape.three_d = some_point(spec, {"dimension"}, [&](const Json& scene) {
    return number_at(scene, {"dimension"}, 2) == 3;
  });
  return shape;
}

std::vector<SweepPoint> expand_points(const SweepSpec& spec) {
  std::vector<SweepPoint> points;
  const std::int64_t count = point_count(spec);
  points.reserve(static_cast<std::size_t>(count));
  for (std::int64_t i = 0; i < count; ++i) points.push_back(point_at(spec, i));
  return points;
}

Scene scene_of_point(const SweepPoint& point, const Limits& limits) {
  try {
    return scene_from_json(point.scene, limits);
  } catch (const InputError& e) {
    throw InputError(index_key("points", static_cast<std::size_t>(point.index)),
                     std::string(e.what()) + " (parameters " + point.parameters.dump() + ")");
  }
}

std::string point_hash(const Scene& scene) {
  return point_hash_of_text(scene_to_json(scene).dump());
}

std::string point_hash_of_text(std::string_view canonical_scene) {
  std::string text;
  text.reserve(canonical_scene.size() + 32);
  text.append(canonical_scene).append(engine_version());
  std::uint8_t digest[SHA256_DIGEST_LENGTH];
  SHA2_CTX context;
  SHA256Init(&context);
  SHA256Update(&context, reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
  SHA256Final(digest, &context);
  constexpr unsigned int length = SHA256_DIGEST_LENGTH;
  static constexpr char hex[] = "0123456789abcdef";
  std::string out;
  out.reserve(2 * length);
  for (unsigned int i = 0; i < length; ++i) {
    out += hex[digest[i] >> 4];
    out += hex[digest[i] & 0xf];
  }
  return out;
}

namespace {

/// A marker no canonical scene can hold (its only strings are the names of closed sets).
std::string marker_of(std::size_t axis) {
  return "@sphbim-axis-" + std::to_string(axis) + "@";
}

/// Cuts `text` at the quoted markers of `count` axes: the pieces between them, and which
/// axis comes at each cut. False unless each marker is there exactly once.
bool cut_at_markers(const std::string& text, std::size_t count, std::vector<std::string>& pieces,
                    std::vector<std::size_t>& order) {
  struct Cut {
    std::size_t at, length, axis;
  };
  std::vector<Cut> cuts;
  for (std::size_t a = 0; a < count; ++a) {
    const std::string quoted = "\"" + marker_of(a) + "\"";
    const std::size_t at = text.find(quoted);
    if (at == std::string::npos || text.find(quoted, at + 1) != std::string::npos) return false;
    cuts.push_back({at, quoted.size(), a});
  }
  std::sort(cuts.begin(), cuts.end(), [](const Cut& x, const Cut& y) { return x.at < y.at; });
  std::size_t from = 0;
  for (const Cut& c : cuts) {
    pieces.push_back(text.substr(from, c.at - from));
    order.push_back(c.axis);
    from = c.at + c.length;
  }
  pieces.push_back(text.substr(from));
  return true;
}

}  // namespace

std::optional<PointTexts> PointTexts::make(const SweepSpec& spec, const Limits& limits) {
  PointTexts t;
  t.combine_ = spec.combine;
  t.limits_ = limits;
  // 1. The base as a scene, and every axis a number member with its values converted once.
  try {
    t.base_ = scene_from_json(spec.base, limits);
  } catch (const InputError&) {
    return std::nullopt;
  }
  for (const SweepAxis& axis : spec.axes) {
    if (number_member(t.base_, axis.key) == nullptr) return std::nullopt;
    Axis a;
    a.key = axis.key;
    for (const Json& value : axis.values) {
      if (!value.is_number()) return std::nullopt;
      const double x = value.get<double>();
      if (!std::isfinite(x)) return std::nullopt;
      a.numbers.push_back(x);
      a.scene_text.push_back(Json(x).dump());
      a.parameter_text.push_back(value.dump());
    }
    t.axes_.push_back(std::move(a));
  }
  // 2. The canonical base with a marker at each axis key, cut there.
  Json marked = scene_to_json(t.base_);
  Json parameters = Json::object();
  for (std::size_t a = 0; a < t.axes_.size(); ++a) {
    Json* node = &marked;
    for (const std::string& part : split_key(t.axes_[a].key)) {
      if (!node->is_object() || !node->contains(part)) return std::nullopt;
      node = &(*node)[part];
    }
    if (!node->is_number_float()) return std::nullopt;
    *node = marker_of(a);
    parameters[t.axes_[a].key] = marker_of(a);
  }
  if (!cut_at_markers(marked.dump(), t.axes_.size(), t.scene_pieces_, t.scene_order_) ||
      !cut_at_markers(parameters.dump(), t.axes_.size(), t.parameter_pieces_, t.parameter_order_)) {
    return std::nullopt;
  }
  return t;
}

bool PointTexts::write(std::int64_t index, std::string& scene, std::string& parameters,
                       Scene* parsed) const {
  // The digits as point_at takes them: mixed radix, the last axis the fastest; a zip uses
  // the same index on every axis.
  std::vector<std::size_t> digits(axes_.size());
  std::int64_t rest = index;
  Scene s = base_;
  for (std::size_t a = axes_.size(); a-- > 0;) {
    const auto n = static_cast<std::int64_t>(axes_[a].numbers.size());
    digits[a] = static_cast<std::size_t>(combine_ == Combine::zip ? index : rest % n);
    rest /= n;
    *number_member(s, axes_[a].key) = axes_[a].numbers[digits[a]];
  }
  try {
    validate(s, limits_);
  } catch (const std::exception&) {
    return false;
  }
  // The pieces of the base text, and at each cut the text of that axis's value.
  const auto join = [&](std::string& out, const std::vector<std::string>& pieces,
                        const std::vector<std::size_t>& order,
                        std::vector<std::string> Axis::*texts) {
    out.clear();
    out += pieces[0];
    for (std::size_t k = 0; k < order.size(); ++k) {
      const std::size_t a = order[k];
      out += (axes_[a].*texts)[digits[a]];
      out += pieces[k + 1];
    }
  };
  join(scene, scene_pieces_, scene_order_, &Axis::scene_text);
  join(parameters, parameter_pieces_, parameter_order_, &Axis::parameter_text);
  if (parsed != nullptr) *parsed = std::move(s);
  return true;
}

}  // namespace sphbim::io
