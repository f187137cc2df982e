#include "store/points.hpp"

#include <cmath>

#include "io/scene_json.hpp"
#include "sphbim/evaluator.hpp"

namespace sphbim::store {

namespace {

/// True if every number in `value` is finite: the common case, checked without building paths.
bool all_finite(const io::Json& value) {
  if (value.is_number_float()) return std::isfinite(value.get<double>());
  if (value.is_structured()) {
    for (const io::Json& item : value) {
      if (!all_finite(item)) return false;
    }
  }
  return true;
}

std::optional<std::string> find_non_finite_at(const io::Json& value, const std::string& path) {
  if (value.is_number_float()) {
    if (!std::isfinite(value.get<double>())) return path.empty() ? std::string("/") : path;
    return std::nullopt;
  }
  if (value.is_object()) {
    for (const auto& [key, item] : value.items()) {
      if (auto found = find_non_finite_at(item, path + "/" + key)) return found;
    }
  } else if (value.is_array()) {
    for (std::size_t i = 0; i < value.size(); ++i) {
      if (auto found = find_non_finite_at(value[i], path + "/" + std::to_string(i))) return found;
    }
  }
  return std::nullopt;
}

}  // namespace

NewPoint canonical_point(const io::SweepPoint& point, const Limits& limits) {
  const Scene scene = io::scene_of_point(point, limits);
  std::string text = io::scene_to_json(scene).dump();
  std::string hash = io::point_hash_of_text(text);
  return {point.index, std::move(hash), point.parameters.dump(), std::move(text)};
}

std::vector<NewPoint> canonical_points(const io::SweepSpec& spec, const Limits& limits) {
  const std::int64_t count = io::point_count(spec);
  std::vector<NewPoint> points(static_cast<std::size_t>(count));
  // Texts cut from the canonical base where they can be (see io::PointTexts); a bad point
  // goes through the full parse, which names what is wrong with it.
  const auto texts = io::PointTexts::make(spec, limits);
  for (std::int64_t i = 0; i < count; ++i) {
    NewPoint& p = points[static_cast<std::size_t>(i)];
    if (texts && texts->write(i, p.scene, p.parameters)) {
      p.index = i;
      p.hash = io::point_hash_of_text(p.scene);
    } else {
      p = canonical_point(io::point_at(spec, i), limits);
    }
  }
  return points;
}

std::optional<std::string> find_non_finite(const io::Json& value) {
  if (all_finite(value)) return std::nullopt;
  return find_non_finite_at(value, "");
}

}  // namespace sphbim::store
