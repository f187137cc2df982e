#include "io/scene_json.hpp"

#include <array>
#include <utility>

#include "io/json_read.hpp"
#include "sphbim/evaluator.hpp"

namespace sphbim::io {
namespace {

// ---- names of the closed sets, as the JSON spells them -------------------------------------

template <class E, std::size_t N>
using NameTable = std::array<std::pair<const char*, E>, N>;

constexpr NameTable<KernelType, 3> kKernelNames = {{{"wendland_c2", KernelType::wendland_c2},
                                                    {"wendland_c4", KernelType::wendland_c4},
                                                    {"wendland_c6", KernelType::wendland_c6}}};
constexpr NameTable<Operator, 3> kOperatorNames = {{{"plain", Operator::plain},
                                                    {"difference", Operator::difference},
                                                    {"symmetric", Operator::symmetric}}};
constexpr NameTable<SigmaRelativeTo, 2> kRelativeToNames = {
    {{"R", SigmaRelativeTo::R}, {"dx", SigmaRelativeTo::dx}}};
constexpr NameTable<WallType, 1> kWallNames = {{{"plane", WallType::plane}}};

/// The outputs a scene may ask for, with the OutputSet flag each one sets.
constexpr std::array<std::pair<const char*, bool OutputSet::*>, 5> kOutputNames = {{
    {"terms", &OutputSet::terms},
    {"E_dx", &OutputSet::E_dx},
    {"E_dl", &OutputSet::E_dl},
    {"E_discr", &OutputSet::E_discr},
    {"E_smooth", &OutputSet::E_smooth},
}};

template <class Table>
std::string known_names(const Table& table) {
  std::string known;
  for (const auto& entry : table) known += (known.empty() ? "" : ", ") + std::string(entry.first);
  return known;
}

template <class E, std::size_t N>
E read_name(const Json& value, const std::string& path, const NameTable<E, N>& table) {
  const std::string name = read_string(value, path);
  for (const auto& [text, e] : table) {
    if (name == text) return e;
  }
  throw InputError(path, "unknown value \"" + name + "\" (known: " + known_names(table) + ")");
}

template <class E, std::size_t N>
const char* name_of(E e, const NameTable<E, N>& table) {
  for (const auto& [text, entry] : table) {
    if (entry == e) return text;
  }
  return "?";
}

// ---- vectors and matrices ------------------------------------------------------------------

/// An array of exactly n numbers, stored in the leading components of a 3-vector (z = 0 in 2D).
Vec3Param read_vector(const Json& value, const std::string& path, int n) {
  const Json& array = read_array(value, path);
  if (array.size() != static_cast<std::size_t>(n)) {
    throw InputError(path, "expected " + std::to_string(n) + " numbers");
  }
  Vec3Param v = Vec3Param::Zero();
  for (int i = 0; i < n; ++i) v[i] = read_number(array[i], index_key(path, i));
  return v;
}

/// n rows of n numbers, symmetric (the quadratic field's Hessian).
Mat3Param read_symmetric_matrix(const Json& value, const std::string& path, int n) {
  const Json& rows = read_array(value, path);
  if (rows.size() != static_cast<std::size_t>(n)) {
    throw InputError(path, "expected " + std::to_string(n) + " rows");
  }
  Mat3Param m = Mat3Param::Zero();
  for (int i = 0; i < n; ++i) m.row(i) = read_vector(rows[i], index_key(path, i), n).transpose();
  if (!(m - m.transpose()).isZero(0.0)) throw InputError(path, "must be symmetric");
  return m;
}

Json vector_json(const Vec3Param& v, int n) {
  Json array = Json::array();
  for (int i = 0; i < n; ++i) array.push_back(v[i]);
  return array;
}

Json matrix_json(const Mat3Param& m, int n) {
  Json rows = Json::array();
  for (int i = 0; i < n; ++i) rows.push_back(vector_json(m.row(i).transpose(), n));
  return rows;
}

// ---- scene parts ---------------------------------------------------------------------------

constexpr std::int64_t kIntMax = std::numeric_limits<int>::max();

KernelSpec read_kernel(const Json& value, const std::string& path) {
  const ObjectReader r(value, path, {"type", "R"});
  KernelSpec kernel;
  r.optional("type", [&](const Json& v, const std::string& k) {
    kernel.type = read_name(v, k, kKernelNames);
  });
  r.optional("R", [&](const Json& v, const std::string& k) { kernel.R = read_number(v, k); });
  return kernel;
}

WallType read_wall(const Json& value, const std::string& path) {
  const ObjectReader r(value, path, {"type"});
  WallType wall = WallType::plane;
  r.optional("type",
             [&](const Json& v, const std::string& k) { wall = read_name(v, k, kWallNames); });
  return wall;
}

template <class F>
F read_field_params(const ObjectReader& r, int dim);

template <>
AffineField read_field_params<AffineField>(const ObjectReader& r, int dim) {
  AffineField f;
  r.optional("c", [&](const Json& v, const std::string& k) { f.c = read_number(v, k); });
  r.optional("g", [&](const Json& v, const std::string& k) { f.g = read_vector(v, k, dim); });
  return f;
}

template <>
QuadraticField read_field_params<QuadraticField>(const ObjectReader& r, int dim) {
  QuadraticField f;
  r.optional("c", [&](const Json& v, const std::string& k) { f.c = read_number(v, k); });
  r.optional("g", [&](const Json& v, const std::string& k) { f.g = read_vector(v, k, dim); });
  r.optional("H",
             [&](const Json& v, const std::string& k) { f.H = read_symmetric_matrix(v, k, dim); });
  return f;
}

template <>
SineField read_field_params<SineField>(const ObjectReader& r, int dim) {
  SineField f;
  r.optional("A", [&](const Json& v, const std::string& k) { f.A = read_number(v, k); });
  r.optional("k", [&](const Json& v, const std::string& k) { f.k = read_vector(v, k, dim); });
  r.optional("p", [&](const Json& v, const std::string& k) { f.p = read_number(v, k); });
  return f;
}

template <>
ExponentialField read_field_params<ExponentialField>(const ObjectReader& r, int dim) {
  ExponentialField f;
  r.optional("A", [&](const Json& v, const std::string& k) { f.A = read_number(v, k); });
  r.optional("k", [&](const Json& v, const std::string& k) { f.k = read_vector(v, k, dim); });
  return f;
}

/// The field's type decides which other keys exist, so it is read before the keys are checked.
Field read_field(const Json& value, const std::string& path, int dim) {
  if (!value.is_object()) throw InputError(path, "expected an object");
  std::string type = "affine";
  if (const auto it = value.find("type"); it != value.end()) {
    type = read_string(*it, join_key(path, "type"));
  }
  if (type == "affine") {
    return read_field_params<AffineField>(ObjectReader(value, path, {"type", "c", "g"}), dim);
  }
  if (type == "quadratic") {
    return read_field_params<QuadraticField>(ObjectReader(value, path, {"type", "c", "g", "H"}),
                                             dim);
  }
  if (type == "sine") {
    return read_field_params<SineField>(ObjectReader(value, path, {"type", "A", "k", "p"}), dim);
  }
  if (type == "exponential") {
    return read_field_params<ExponentialField>(ObjectReader(value, path, {"type", "A", "k"}), dim);
  }
  throw InputError(join_key(path, "type"),
                   "unknown value \"" + type + "\" (known: affine, quadratic, sine, exponential)");
}

DisorderSpec read_disorder(const Json& value, const std::string& path) {
  const ObjectReader r(value, path, {"sigma", "relative_to", "seed", "realizations"});
  DisorderSpec d;
  r.optional("sigma", [&](const Json& v, const std::string& k) { d.sigma = read_number(v, k); });
  r.optional("relative_to", [&](const Json& v, const std::string& k) {
    d.relative_to = read_name(v, k, kRelativeToNames);
  });
  r.optional("seed", [&](const Json& v, const std::string& k) { d.seed = read_unsigned(v, k); });
  r.optional("realizations", [&](const Json& v, const std::string& k) {
    d.realizations = static_cast<int>(read_integer(v, k, 1, kIntMax));
  });
  return d;
}

ParticleSpec read_particles(const Json& value, const std::string& path, int dim) {
  const ObjectReader r(value, path, {"R_over_dx", "offset", "disorder"});
  ParticleSpec p;
  r.optional("R_over_dx",
             [&](const Json& v, const std::string& k) { p.R_over_dx = read_number(v, k); });
  r.optional("offset", [&](const Json& v, const std::string& k) {
    p.offset = read_vector(v, k, dim);  // (ox, oy) in 2D, (ox, oy, oz) in 3D
  });
  r.optional("disorder",
             [&](const Json& v, const std::string& k) { p.disorder = read_disorder(v, k); });
  return p;
}

FaceSpec read_faces(const Json& value, const std::string& path) {
  const ObjectReader r(value, path, {"R_over_dl", "offset", "points_per_face"});
  FaceSpec f;
  r.optional("R_over_dl",
             [&](const Json& v, const std::string& k) { f.R_over_dl = read_number(v, k); });
  r.optional("offset", [&](const Json& v, const std::string& k) { f.offset = read_number(v, k); });
  r.optional("points_per_face", [&](const Json& v, const std::string& k) {
    f.points_per_face = static_cast<int>(read_integer(v, k, 1, kIntMax));
  });
  return f;
}

std::vector<Scalar> read_probes(const Json& value, const std::string& path) {
  const ObjectReader r(value, path, {"d_over_R"});
  std::vector<Scalar> probes = Scene{}.probes_d_over_R;
  r.optional("d_over_R", [&](const Json& v, const std::string& k) {
    const Json& array = read_array(v, k);
    if (array.empty()) throw InputError(k, "needs at least one probe");
    probes.clear();
    for (std::size_t i = 0; i < array.size(); ++i) {
      probes.push_back(read_number(array[i], index_key(k, i)));
    }
  });
  return probes;
}

OutputSet read_outputs(const Json& value, const std::string& path) {
  const Json& array = read_array(value, path);
  if (array.empty())
    throw InputError(path, "must name at least one of " + known_names(kOutputNames));
  OutputSet outputs{false, false, false, false, false};
  for (std::size_t i = 0; i < array.size(); ++i) {
    const std::string key = index_key(path, i);
    const std::string name = read_string(array[i], key);
    bool known = false;
    for (const auto& [text, flag] : kOutputNames) {
      if (name != text) continue;
      if (outputs.*flag) throw InputError(key, "\"" + name + "\" is listed twice");
      outputs.*flag = known = true;
    }
    if (!known) {
      throw InputError(
          key, "unknown output \"" + name + "\" (known: " + known_names(kOutputNames) + ")");
    }
  }
  return outputs;
}

Json field_json(const Field& field, int dim) {
  return std::visit(
      [dim](const auto& f) -> Json {
        using F = std::decay_t<decltype(f)>;
        if constexpr (std::is_same_v<F, AffineField>) {
          return {{"type", "affine"}, {"c", f.c}, {"g", vector_json(f.g, dim)}};
        } else if constexpr (std::is_same_v<F, QuadraticField>) {
          return {{"type", "quadratic"},
                  {"c", f.c},
                  {"g", vector_json(f.g, dim)},
                  {"H", matrix_json(f.H, dim)}};
        } else if constexpr (std::is_same_v<F, SineField>) {
          return {{"type", "sine"}, {"A", f.A}, {"k", vector_json(f.k, dim)}, {"p", f.p}};
        } else {
          return {{"type", "exponential"}, {"A", f.A}, {"k", vector_json(f.k, dim)}};
        }
      },
      field);
}

Json outputs_json(const OutputSet& outputs) {
  Json names = Json::array();
  for (const auto& [text, flag] : kOutputNames) {
    if (outputs.*flag) names.push_back(text);
  }
  return names;
}

// ---- results -------------------------------------------------------------------------------

/// A number for one realization, statistics for several, null when undefined (zero reference).
Json error_json(const ErrorValue& e) {
  if (e.value) return *e.value;
  if (e.stats) {
    const ErrorStats& s = *e.stats;
    return {{"mean", s.mean},   {"std", s.std},
            {"rms", s.rms},     {"min", s.min},
            {"max", s.max},     {"stderr", s.standard_error},
            {"count", s.count}, {"undefined", s.undefined}};
  }
  return nullptr;
}

Json term_json(const Term& t) {
  return {{"exact", t.has_exact ? Json(t.exact) : Json(nullptr)},
          {"discrete", t.has_discrete ? Json(t.discrete) : Json(nullptr)},
          {"exact_error_estimate", t.has_exact ? Json(t.exact_error_estimate) : Json(nullptr)}};
}

Json cost_json(const Cost& c) {
  return {{"particles", c.particles},
          {"faces", c.faces},
          {"fluid_seconds", c.fluid_seconds},
          {"boundary_seconds", c.boundary_seconds},
          {"realizations", c.realizations},
          {"fluid_reused", c.fluid_reused},
          {"boundary_reused", c.boundary_reused}};
}

Json probe_json(const ProbeResult& p, const OutputSet& outputs) {
  Json j = {{"d_over_R", p.d_over_R}, {"gamma", p.gamma}, {"exact_gradient", p.exact_gradient}};
  if (outputs.terms) {
    j["fluid"] = term_json(p.fluid);
    j["boundary"] = term_json(p.boundary);
  }
  Json errors = Json::object();
  const std::array<std::pair<const char*, const ErrorValue*>, 4> all = {
      {{"E_dx", &p.E_dx}, {"E_dl", &p.E_dl}, {"E_discr", &p.E_discr}, {"E_smooth", &p.E_smooth}}};
  for (const auto& [name, value] : all) {
    for (const auto& [text, flag] : kOutputNames) {
      if (std::string_view(text) == name && outputs.*flag) errors[name] = error_json(*value);
    }
  }
  j["errors"] = std::move(errors);
  j["cost"] = cost_json(p.cost);
  return j;
}

}  // namespace

Scene scene_from_json(const Json& j, const Limits& limits) {
  const ObjectReader r(j, "",
                       {"dimension", "kernel", "wall", "field", "particles", "faces", "operator",
                        "probes", "origin_along_wall", "outputs"});
  Scene s;
  r.optional("dimension", [&](const Json& v, const std::string& k) {
    s.dimension = static_cast<int>(read_integer(v, k, 2, 3));
  });
  r.optional("kernel", [&](const Json& v, const std::string& k) { s.kernel = read_kernel(v, k); });
  r.optional("wall", [&](const Json& v, const std::string& k) { s.wall = read_wall(v, k); });
  r.optional("field",
             [&](const Json& v, const std::string& k) { s.field = read_field(v, k, s.dimension); });
  r.optional("particles", [&](const Json& v, const std::string& k) {
    s.particles = read_particles(v, k, s.dimension);
  });
  r.optional("faces", [&](const Json& v, const std::string& k) { s.faces = read_faces(v, k); });
  r.optional("operator",
             [&](const Json& v, const std::string& k) { s.op = read_name(v, k, kOperatorNames); });
  r.optional("probes",
             [&](const Json& v, const std::string& k) { s.probes_d_over_R = read_probes(v, k); });
  r.optional("origin_along_wall",
             [&](const Json& v, const std::string& k) { s.origin_along_wall = read_number(v, k); });
  r.optional("outputs",
             [&](const Json& v, const std::string& k) { s.outputs = read_outputs(v, k); });
  try {
    validate(s, limits);
  } catch (const InvalidScene& e) {
    // The engine's message is "key: reason"; keep the reason, the key travels separately.
    const std::string what = e.what();
    const std::string prefix = e.key() + ": ";
    throw InputError(e.key(), what.starts_with(prefix) ? what.substr(prefix.size()) : what);
  }
  return s;
}

Json scene_to_json(const Scene& s) {
  const DisorderSpec& d = s.particles.disorder;
  return {
      {"dimension", s.dimension},
      {"kernel", {{"type", name_of(s.kernel.type, kKernelNames)}, {"R", s.kernel.R}}},
      {"wall", {{"type", name_of(s.wall, kWallNames)}}},
      {"field", field_json(s.field, s.dimension)},
      {"particles",
       {{"R_over_dx", s.particles.R_over_dx},
        {"offset", vector_json(s.particles.offset, s.dimension)},
        {"disorder",
         {{"sigma", d.sigma},
          {"relative_to", name_of(d.relative_to, kRelativeToNames)},
          {"seed", d.seed},
          {"realizations", d.realizations}}}}},
      {"faces",
       {{"R_over_dl", s.faces.R_over_dl},
        {"offset", s.faces.offset},
        {"points_per_face", s.faces.points_per_face}}},
      {"operator", name_of(s.op, kOperatorNames)},
      {"probes", {{"d_over_R", s.probes_d_over_R}}},
      {"origin_along_wall", s.origin_along_wall},
      {"outputs", outputs_json(s.outputs)},
  };
}

Scalar* number_member(Scene& s, std::string_view key) {
  // Each one is read in scene_from_json by one read_number into this member and written by
  // scene_to_json from it; keep the list in step with both (a test compares the two paths).
  if (key == "kernel.R") return &s.kernel.R;
  if (key == "particles.R_over_dx") return &s.particles.R_over_dx;
  if (key == "particles.disorder.sigma") return &s.particles.disorder.sigma;
  if (key == "faces.R_over_dl") return &s.faces.R_over_dl;
  if (key == "faces.offset") return &s.faces.offset;
  if (key == "origin_along_wall") return &s.origin_along_wall;
  return nullptr;
}

Json stored_result_to_json(const Scene& scene, const SceneResult& result) {
  Json probes = Json::array();
  for (const ProbeResult& p : result.probes) probes.push_back(probe_json(p, scene.outputs));
  return {{"engine_version", engine_version()}, {"probes", std::move(probes)}};
}

Json result_to_json(const Scene& scene, const SceneResult& result) {
  Json j = stored_result_to_json(scene, result);
  j["scene"] = scene_to_json(scene);
  return j;
}

}  // namespace sphbim::io
