#pragma once
// Scene <-> JSON. The keys and defaults are documented in README.md ("Scene keys").

#include "io/json_input.hpp"
#include "sphbim/result.hpp"
#include "sphbim/scene.hpp"

namespace sphbim::io {

/// A scene from its JSON object: every key optional with its documented default; an unknown
/// key, a wrong type or a bad value throws InputError naming the key. Also runs
/// sphbim::validate and converts its InvalidScene into InputError.
Scene scene_from_json(const Json& j, const Limits& limits = {});

/// The canonical JSON of a scene: every key present, in a fixed order, so equal scenes give
/// equal text (the basis of the point hash).
Json scene_to_json(const Scene& scene);

/// The member a dotted scene key sets, when the key names one number that scene_from_json
/// reads alone (read_number, whatever the other keys hold) and scene_to_json writes back as
/// that number: setting the member of a parsed scene is then the same as setting the key in
/// its JSON and parsing again. Null for every other key (the dimension, the field's
/// parameters, names, integers, lists), which only the full parse handles.
Scalar* number_member(Scene& scene, std::string_view key);

/// The result of `sphbim eval`: {"engine_version", "scene", "probes": [...]}. Every probe has
/// its position and, for a gradient, its vectors; the errors are those the outputs asked for.
Json result_to_json(const Scene& scene, const SceneResult& result);

/// The result as a sweep database stores it: {"engine_version", "probes": [...]}, the
/// result_to_json without its scene, which the database holds once per point hash (table
/// `scenes`) and joins back when it is read.
Json stored_result_to_json(const Scene& scene, const SceneResult& result);

}  // namespace sphbim::io
