#pragma once
// A parameter sweep: a base scene plus axes, combined as a product or zipped. The same spec
// is taken by `sphbim sweep` and by POST /v1/sweeps.
//
//   {"base": {scene}, "combine": "product" | "zip",
//    "axes": [{"key": "particles.R_over_dx", "list": [2, 3, 4]},
//             {"key": "faces.R_over_dl", "linspace": {"start": 1, "stop": 10, "count": 91}},
//             {"key": "...", "logspace": {"start": 1, "stop": 3, "count": 5}}     (10^start..)
//             {"key": "...", "geometric": {"start": 2, "ratio": 2, "count": 6}}]} (x0 r^k)

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "io/json_input.hpp"
#include "io/result_table.hpp"
#include "sphbim/scene.hpp"

namespace sphbim::io {

enum class Combine { product, zip };

struct SweepAxis {
  std::string key;           ///< dotted path into the scene JSON
  std::vector<Json> values;  ///< expanded values
};

struct SweepSpec {
  Json base = Json::object();
  std::vector<SweepAxis> axes;
  Combine combine = Combine::product;
};

struct SweepLimits {
  std::int64_t max_points = 1'000'000;
};

/// One point of a sweep: its axis values and the full scene JSON (base with the values set).
struct SweepPoint {
  std::int64_t index = 0;
  Json parameters = Json::object();  ///< {"particles.R_over_dx": 3, ...}
  Json scene = Json::object();
};

/// Parses and checks a spec: unknown keys, axes naming keys that do not exist in a scene,
/// zipped axes of different lengths, a point count above the limit. The base scene and the
/// first point are validated as scenes.
SweepSpec sweep_from_json(const Json& j, const SweepLimits& limits = {});

std::int64_t point_count(const SweepSpec& spec);

/// The shape of the sweep's results: statistics columns when some point draws several
/// realizations of a disordered lattice. Only the axes that set the disorder are walked.
ResultShape result_shape(const SweepSpec& spec);

/// The points in a fixed order (the last axis varies fastest for a product).
std::vector<SweepPoint> expand_points(const SweepSpec& spec);

/// Point `index` of expand_points(spec) alone, for callers that stream a large sweep.
SweepPoint point_at(const SweepSpec& spec, std::int64_t index);

/// The point's scene, validated; an InputError names the point ("points[12]") and its
/// parameters, with the scene key in the message.
Scene scene_of_point(const SweepPoint& point, const Limits& limits = {});

/// Stable identity of a point: SHA-256 (hex) of the canonical scene JSON and the engine version.
std::string point_hash(const Scene& scene);
/// point_hash from the canonical scene text itself (scene_to_json(scene).dump()).
std::string point_hash_of_text(std::string_view canonical_scene);

/// The canonical texts of a sweep's points without a parse of each point, for sweeps whose
/// axis keys are all number_member keys (the common R/dx, R/dl refinement sweeps):
///   scene       the canonical base text with each axis value, as scene_to_json writes that
///               number, at its key: the text scene_to_json(scene_of_point(point)).dump()
///               gives, since parsing the point sets exactly those members of the base scene;
///   parameters  point.parameters.dump(), the keys in their sorted order;
/// each point's scene is still checked by sphbim::validate. make() gives nothing when an axis
/// key needs the full parse; write() returns false for a point that does not validate (ask
/// scene_of_point for its error).
class PointTexts {
 public:
  static std::optional<PointTexts> make(const SweepSpec& spec, const Limits& limits = {});
  /// `parsed`, if given, receives the point's scene itself (what parsing `scene` gives).
  bool write(std::int64_t index, std::string& scene, std::string& parameters,
             Scene* parsed = nullptr) const;

 private:
  struct Axis {
    std::string key;
    std::vector<Scalar> numbers;              ///< the values as the scene holds them
    std::vector<std::string> scene_text;      ///< ... as scene_to_json writes them
    std::vector<std::string> parameter_text;  ///< ... as the user wrote them (Json::dump)
  };
  PointTexts() = default;

  Combine combine_ = Combine::product;
  Limits limits_;
  Scene base_;
  std::vector<Axis> axes_;
  /// The canonical base text cut where the axis values go: pieces_[0], value of
  /// order_[0], pieces_[1], ...
  std::vector<std::string> scene_pieces_;
  std::vector<std::size_t> scene_order_;
  std::vector<std::string> parameter_pieces_;
  std::vector<std::size_t> parameter_order_;
};

}  // namespace sphbim::io
