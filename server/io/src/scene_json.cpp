#include "io/scene_json.hpp"

#include <array>
#include <limits>
#include <utility>

#include "io/json_read.hpp"
#include "io/mesh_file.hpp"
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
/// The JSON's names of the alternatives of the wall and of the quantity.
enum class WallKind { plane, polygon, mesh };
enum class QuantityKind { gradient, divergence };
constexpr NameTable<WallKind, 3> kWallNames = {
    {{"plane", WallKind::plane}, {"polygon", WallKind::polygon}, {"mesh", WallKind::mesh}}};
constexpr NameTable<FluidSide, 2> kFluidSideNames = {
    {{"inside", FluidSide::inside}, {"outside", FluidSide::outside}}};
constexpr NameTable<QuantityKind, 2> kQuantityNames = {
    {{"gradient", QuantityKind::gradient}, {"divergence", QuantityKind::divergence}}};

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

/// A point of the plane: exactly 2 numbers.
Vec2 read_point(const Json& value, const std::string& path) {
  return read_vector(value, path, 2).head<2>();
}

/// A list of points of the plane, each "path[i]".
std::vector<Vec2> read_points(const Json& value, const std::string& path) {
  const Json& array = read_array(value, path);
  std::vector<Vec2> points;
  for (std::size_t i = 0; i < array.size(); ++i) {
    points.push_back(read_point(array[i], index_key(path, i)));
  }
  return points;
}

/// A list of points of `dim` numbers each (z = 0 in 2D), each "path[i]".
std::vector<Vec3> read_points(const Json& value, const std::string& path, int dim) {
  const Json& array = read_array(value, path);
  std::vector<Vec3> points;
  points.reserve(array.size());
  for (std::size_t i = 0; i < array.size(); ++i)
    points.push_back(read_vector(array[i], index_key(path, i), dim));
  return points;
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

Json point_json(const Vec2& p) {
  return Json::array({p.x(), p.y()});
}

Json points_json(const std::vector<Vec2>& points) {
  Json array = Json::array();
  for (const Vec2& p : points) array.push_back(point_json(p));
  return array;
}

/// The points of a 2D scene's probes (their z is 0).
Json points_json(const std::vector<Vec3>& points, int dim) {
  Json array = Json::array();
  for (const Vec3& p : points) array.push_back(vector_json(p, dim));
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

/// The value of `type` in the object at `path` (`fallback` when absent), read before the other
/// keys because it decides which of them exist.
template <class E, std::size_t N>
E read_type_first(const Json& value, const std::string& path, const NameTable<E, N>& table,
                  E fallback) {
  if (!value.is_object()) throw InputError(path, "expected an object");
  const auto it = value.find("type");
  return it == value.end() ? fallback : read_name(*it, join_key(path, "type"), table);
}

/// Refuses the keys of `value` that exist only for another choice, before ObjectReader would
/// call them unknown: they are known keys in the wrong place.
void refuse_keys(const Json& value, const std::string& path,
                 std::initializer_list<std::string_view> keys, const std::string& reason) {
  for (const std::string_view key : keys) {
    if (value.contains(key)) throw InputError(join_key(path, key), reason);
  }
}

PolygonSpec read_polygon(const ObjectReader& r) {
  PolygonSpec polygon;
  const Json* vertices = r.find("vertices");
  if (vertices == nullptr) throw InputError(r.path_of("vertices"), "a polygon wall needs them");
  polygon.vertices = read_points(*vertices, r.path_of("vertices"));  // validate counts them
  r.optional("closed",
             [&](const Json& v, const std::string& k) { polygon.closed = read_bool(v, k); });
  r.optional("fluid", [&](const Json& v, const std::string& k) {
    if (!polygon.closed) throw InputError(k, "applies to a closed wall only (\"closed\": true)");
    polygon.fluid = read_name(v, k, kFluidSideNames);
  });
  return polygon;
}

/// The wall's type decides which other keys exist, so it is read first (as the field's is).
/// A closed triangle mesh: its vertices (3 numbers each) and triangles (3 vertex indices each),
/// or an STL or OBJ file holding them (a path relative to the working directory); the engine
/// checks the mesh itself (wall.triangles[t]: degenerate, ...).
MeshSpec read_mesh(const ObjectReader& r) {
  MeshSpec mesh;
  if (const Json* file = r.find("file")) {
    if (r.find("vertices") != nullptr || r.find("triangles") != nullptr)
      throw InputError(r.path_of("file"), "give either a file or vertices and triangles");
    mesh = read_mesh_file(read_string(*file, r.path_of("file")));
    r.optional("fluid", [&](const Json& v, const std::string& k) {
      mesh.fluid = read_name(v, k, kFluidSideNames);
    });
    return mesh;
  }
  const auto required = [&](std::string_view key) -> const Json& {
    const Json* v = r.find(key);
    if (v == nullptr) throw InputError(r.path_of(key), "a mesh wall needs vertices and triangles");
    return *v;
  };
  mesh.vertices = read_points(required("vertices"), r.path_of("vertices"), 3);
  const std::string triangles_key = r.path_of("triangles");
  const Json& triangles = read_array(required("triangles"), triangles_key);
  mesh.triangles.reserve(triangles.size());
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const std::string key = index_key(triangles_key, t);
    const Json& corners = read_array(triangles[t], key);
    if (corners.size() != 3) throw InputError(key, "expected 3 vertex indices");
    std::array<int, 3> triangle{};
    for (int c = 0; c < 3; ++c)
      triangle[c] = static_cast<int>(
          read_integer(corners[c], index_key(key, c), 0, std::numeric_limits<int>::max()));
    mesh.triangles.push_back(triangle);
  }
  r.optional("fluid", [&](const Json& v, const std::string& k) {
    mesh.fluid = read_name(v, k, kFluidSideNames);
  });
  return mesh;
}

WallSpec read_wall(const Json& value, const std::string& path) {
  switch (read_type_first(value, path, kWallNames, WallKind::plane)) {
    case WallKind::plane: {
      refuse_keys(value, path, {"vertices", "fluid"},
                  "applies to \"type\": \"polygon\" or \"mesh\" only");
      refuse_keys(value, path, {"closed"}, "applies to \"type\": \"polygon\" only");
      refuse_keys(value, path, {"triangles", "file"}, "applies to \"type\": \"mesh\" only");
      const ObjectReader checks_the_keys(value, path, {"type"});
      return PlaneWall{};
    }
    case WallKind::mesh:
      return read_mesh(
          ObjectReader(value, path, {"type", "vertices", "triangles", "fluid", "file"}));
    case WallKind::polygon:
      break;
  }
  return read_polygon(ObjectReader(value, path, {"type", "vertices", "closed", "fluid"}));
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

/// The divergence's field {"type": "vector", "x": {...}, "y": {...}[, "z": {...}]}, each
/// component a scalar field (read_field); "z" in 3D only.
VectorField read_vector_field(const Json& value, const std::string& path, int dim) {
  const ObjectReader r = dim == 3 ? ObjectReader(value, path, {"type", "x", "y", "z"})
                                  : ObjectReader(value, path, {"type", "x", "y"});
  VectorField u;
  r.optional("x", [&](const Json& v, const std::string& k) { u.x = read_field(v, k, dim); });
  r.optional("y", [&](const Json& v, const std::string& k) { u.y = read_field(v, k, dim); });
  if (dim == 3)
    r.optional("z", [&](const Json& v, const std::string& k) { u.z = read_field(v, k, dim); });
  return u;
}

/// `field`, a scalar field for the gradient or a vector field for the divergence: the scene's
/// quantity (read before) decides which; the gradient's direction is set by the probes.
void read_scene_field(const Json& value, const std::string& path, int dimension,
                      Quantity& quantity) {
  if (!value.is_object()) throw InputError(path, "expected an object");
  const bool typed = value.contains("type");
  const std::string type_key = typed ? join_key(path, "type") : path;
  const bool is_vector = typed && read_string(value["type"], type_key) == "vector";
  if (auto* divergence = std::get_if<Divergence>(&quantity)) {
    if (!is_vector) {
      throw InputError(type_key,
                       "\"quantity\": \"divergence\" takes a vector field: {\"type\": "
                       "\"vector\", \"x\": {...}, \"y\": {...}}");
    }
    divergence->field = read_vector_field(value, path, dimension);
  } else {
    if (is_vector) {
      throw InputError(type_key,
                       "a vector field needs \"quantity\": \"divergence\"; the gradient "
                       "takes a scalar field");
    }
    std::get<Gradient>(quantity).field = read_field(value, path, dimension);
  }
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

/// The most probes a segment expands into (as many as the largest document holds as points).
constexpr std::int64_t kMaxSegmentProbes = 1'000'000;

/// `count` points evenly spaced from `from` to `to`, both ends included.
std::vector<Vec3> read_segment(const Json& value, const std::string& path, int dim) {
  const ObjectReader r(value, path, {"from", "to", "count"});
  const auto required = [&](std::string_view key) -> const Json& {
    const Json* v = r.find(key);
    if (v == nullptr) throw InputError(r.path_of(key), "a segment needs from, to and count");
    return *v;
  };
  const Vec3 from = read_vector(required("from"), r.path_of("from"), dim);
  const Vec3 to = read_vector(required("to"), r.path_of("to"), dim);
  const auto count = read_integer(required("count"), r.path_of("count"), 1, kMaxSegmentProbes);
  std::vector<Vec3> points;
  for (std::int64_t i = 0; i < count; ++i) {
    const Scalar t = count == 1 ? 0.0 : static_cast<Scalar>(i) / static_cast<Scalar>(count - 1);
    points.push_back((1.0 - t) * from + t * to);  // this form gives both ends exactly
  }
  return points;
}

std::vector<Scalar> read_probe_distances(const Json& value, const std::string& path) {
  const Json& array = read_array(value, path);
  if (array.empty()) throw InputError(path, "needs at least one probe");
  std::vector<Scalar> probes;
  for (std::size_t i = 0; i < array.size(); ++i) {
    probes.push_back(read_number(array[i], index_key(path, i)));
  }
  return probes;
}

/// Refuses a second of the probe kinds d_over_R, points and segment, in 3D the 2D-only keys,
/// and a direction for the divergence (which has none).
void check_probe_keys(const ObjectReader& r, const Quantity& quantity) {
  const char* given = nullptr;
  for (const char* kind : {"d_over_R", "points", "segment"}) {
    if (r.find(kind) == nullptr) continue;
    if (given != nullptr) {
      throw InputError(r.path_of(kind), std::string("give one of d_over_R, points and segment (") +
                                            given + " is given too)");
    }
    given = kind;
  }
  if (std::holds_alternative<Divergence>(quantity) && r.find("direction") != nullptr)
    throw InputError(r.path_of("direction"),
                     "applies to the gradient only: the divergence is a scalar");
}

/// Exactly one of d_over_R, points and segment (d_over_R = [0] when none is given), and the
/// gradient's direction.
void read_probes(const Json& value, const std::string& path, Scene& s) {
  const ObjectReader r(value, path, {"d_over_R", "points", "segment", "direction"});
  check_probe_keys(r, s.quantity);
  r.optional("d_over_R", [&](const Json& v, const std::string& k) {
    s.probes = NormalProbes{read_probe_distances(v, k)};
  });
  r.optional("points", [&](const Json& v, const std::string& k) {
    std::vector<Vec3> points = read_points(v, k, s.dimension);
    if (points.empty()) throw InputError(k, "needs at least one probe");
    s.probes = PointProbes{std::move(points)};
  });
  r.optional("segment", [&](const Json& v, const std::string& k) {
    s.probes = PointProbes{read_segment(v, k, s.dimension)};
  });
  r.optional("direction", [&](const Json& v, const std::string& k) {
    std::get<Gradient>(s.quantity).direction = read_vector(v, k, s.dimension);
  });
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

/// The scalar field, or for the divergence the vector field.
Json scene_field_json(const Scene& s) {
  if (const auto* g = std::get_if<Gradient>(&s.quantity)) return field_json(g->field, s.dimension);
  const VectorField& u = std::get<Divergence>(s.quantity).field;
  Json j = {
      {"type", "vector"}, {"x", field_json(u.x, s.dimension)}, {"y", field_json(u.y, s.dimension)}};
  if (s.dimension == 3) j["z"] = field_json(u.z, s.dimension);
  return j;
}

Json wall_json(const Scene& s) {
  if (const auto* mesh = std::get_if<MeshSpec>(&s.wall)) return mesh_wall_json(*mesh);
  const auto* polygon = std::get_if<PolygonSpec>(&s.wall);
  if (polygon == nullptr) return {{"type", "plane"}};
  Json j = {{"type", "polygon"},
            {"vertices", points_json(polygon->vertices)},
            {"closed", polygon->closed}};
  if (polygon->closed) j["fluid"] = name_of(polygon->fluid, kFluidSideNames);
  return j;
}

/// A segment is written as its points. The default direction is left out, so that the text of
/// a scene that does not set it (and its point hash) stays the same.
Json probes_json(const Scene& s) {
  Json j = Json::object();
  if (const auto* n = std::get_if<NormalProbes>(&s.probes)) {
    j["d_over_R"] = n->d_over_R;
  } else {
    j["points"] = points_json(std::get<PointProbes>(s.probes).points, s.dimension);
  }
  if (const auto* g = std::get_if<Gradient>(&s.quantity); g && g->direction != Vec3::UnitX())
    j["direction"] = vector_json(g->direction, s.dimension);
  return j;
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

/// A number, or null where the result left the part out.
template <class T>
Json optional_json(const std::optional<T>& value) {
  return value ? Json(*value) : Json(nullptr);
}

Json term_json(const Term& t) {
  return {{"exact", optional_json(t.exact)},
          {"discrete", optional_json(t.discrete)},
          {"exact_error_estimate", optional_json(t.exact_error_estimate)}};
}

Json cost_json(const Cost& c) {
  return {{"particles", c.particles},
          {"faces", c.faces},
          {"runs", c.runs},
          {"fluid_seconds", c.fluid_seconds},
          {"boundary_seconds", c.boundary_seconds},
          {"realizations", c.realizations},
          {"fluid_reused", c.fluid_reused},
          {"boundary_reused", c.boundary_reused}};
}

/// A term's vectors, null where the term left the part out (as term_json).
Json term_vectors_json(const VectorTerm& t, int dimension) {
  auto vector = [dimension](const std::optional<Vec3>& v) {
    return v ? vector_json(*v, dimension) : Json(nullptr);
  };
  return {{"exact", vector(t.exact)}, {"discrete", vector(t.discrete)}};
}

Json vectors_json(const GradientVectors& v, const OutputSet& outputs, int dimension) {
  Json j = {{"exact_gradient", vector_json(v.exact_gradient, dimension)}};
  if (outputs.terms) {
    j["fluid"] = term_vectors_json(v.fluid, dimension);
    j["boundary"] = term_vectors_json(v.boundary, dimension);
  }
  return j;
}

Json probe_json(const ProbeResult& p, const Scene& scene) {
  const OutputSet& outputs = scene.outputs;
  Json j = {{"d_over_R", p.d_over_R},
            {"position", vector_json(p.position, scene.dimension)},
            {"gamma", p.gamma},
            {"exact_gradient", p.exact_gradient}};
  if (outputs.terms) {
    j["fluid"] = term_json(p.fluid);
    j["boundary"] = term_json(p.boundary);
  }
  if (p.vectors) j["vectors"] = vectors_json(*p.vectors, outputs, scene.dimension);
  // The errors the outputs asked for: the result holds exactly those.
  Json errors = Json::object();
  const std::array<std::pair<const char*, const std::optional<ErrorValue>*>, 4> all = {
      {{"E_dx", &p.E_dx}, {"E_dl", &p.E_dl}, {"E_discr", &p.E_discr}, {"E_smooth", &p.E_smooth}}};
  for (const auto& [name, value] : all) {
    if (*value) errors[name] = error_json(**value);
  }
  j["errors"] = std::move(errors);
  j["cost"] = cost_json(p.cost);
  return j;
}

/// An engine refusal under its JSON key. The engine names the scene's values; two are spelled
/// otherwise in the JSON: the closed wall's side, and a segment's probes (its expanded points).
InputError refusal_of(const std::string& key, const std::string& reason, bool from_segment) {
  constexpr std::string_view points = "probes.points[";
  if (from_segment && key.starts_with(points)) {
    const std::string index = key.substr(points.size(), key.find(']') - points.size());
    return InputError("probes.segment", "probe " + index + " of the segment " + reason);
  }
  if (from_segment && key == "probes.points") return InputError("probes.segment", reason);
  return InputError(key, reason);
}

}  // namespace

Scene scene_from_json(const Json& j, const Limits& limits) {
  const ObjectReader r(j, "",
                       {"dimension", "kernel", "wall", "quantity", "field", "particles", "faces",
                        "operator", "probes", "origin_along_wall", "outputs"});
  Scene s;
  // The dimension and the quantity first: they decide how `field` and `probes` read.
  r.optional("dimension", [&](const Json& v, const std::string& k) {
    s.dimension = static_cast<int>(read_integer(v, k, 2, 3));
  });
  r.optional("quantity", [&](const Json& v, const std::string& k) {
    if (read_name(v, k, kQuantityNames) == QuantityKind::divergence) s.quantity = Divergence{};
  });
  r.optional("kernel", [&](const Json& v, const std::string& k) { s.kernel = read_kernel(v, k); });
  r.optional("wall", [&](const Json& v, const std::string& k) { s.wall = read_wall(v, k); });
  r.optional("field", [&](const Json& v, const std::string& k) {
    read_scene_field(v, k, s.dimension, s.quantity);
  });
  r.optional("particles", [&](const Json& v, const std::string& k) {
    s.particles = read_particles(v, k, s.dimension);
  });
  r.optional("faces", [&](const Json& v, const std::string& k) { s.faces = read_faces(v, k); });
  r.optional("operator",
             [&](const Json& v, const std::string& k) { s.op = read_name(v, k, kOperatorNames); });
  r.optional("probes", [&](const Json& v, const std::string& k) { read_probes(v, k, s); });
  r.optional("origin_along_wall",
             [&](const Json& v, const std::string& k) { s.origin_along_wall = read_number(v, k); });
  r.optional("outputs",
             [&](const Json& v, const std::string& k) { s.outputs = read_outputs(v, k); });
  // Refusals of a segment's expanded points are reported under the segment.
  const bool from_segment = j.contains("probes") && j["probes"].contains("segment");
  try {
    validate(s, limits);
  } catch (const InvalidScene& e) {
    // The engine's message is "key: reason"; keep the reason, the key travels separately.
    const std::string what = e.what();
    const std::string prefix = e.key() + ": ";
    throw refusal_of(e.key(), what.starts_with(prefix) ? what.substr(prefix.size()) : what,
                     from_segment);
  }
  return s;
}

Json scene_to_json(const Scene& s) {
  const DisorderSpec& d = s.particles.disorder;
  Json j = {
      {"dimension", s.dimension},
      {"kernel", {{"type", name_of(s.kernel.type, kKernelNames)}, {"R", s.kernel.R}}},
      {"wall", wall_json(s)},
      {"field", scene_field_json(s)},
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
      {"probes", probes_json(s)},
      {"origin_along_wall", s.origin_along_wall},
      {"outputs", outputs_json(s.outputs)},
  };
  // Only when not the default, like the direction: the gradient's texts stay as they were.
  if (std::holds_alternative<Divergence>(s.quantity))
    j["quantity"] = name_of(QuantityKind::divergence, kQuantityNames);
  return j;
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
  for (const ProbeResult& p : result.probes) probes.push_back(probe_json(p, scene));
  return {{"engine_version", engine_version()}, {"probes", std::move(probes)}};
}

Json result_to_json(const Scene& scene, const SceneResult& result) {
  Json j = stored_result_to_json(scene, result);
  j["scene"] = scene_to_json(scene);
  return j;
}

}  // namespace sphbim::io
