#include "sphbim/scene.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <string>

#include "geometry/mesh_geometry.hpp"
#include "geometry/wall_geometry.hpp"
#include "numerics/disorder.hpp"
#include "numerics/references.hpp"
#include "pipeline/scene_checks.hpp"

namespace sphbim {
namespace {

// The checks run on every scene of a sweep: a key is spelled out only when it is thrown.

/// A key "prefix.member" (the member may be empty).
struct Key {
  Key(const char* prefix_, const char* member_ = nullptr) : prefix(prefix_), member(member_) {}
  const char* prefix;
  const char* member;
  std::string text() const { return member ? std::string(prefix) + "." + member : prefix; }
};

void require_finite(Scalar v, Key key) {
  if (!std::isfinite(v)) throw InvalidScene(key.text(), "must be a finite number");
}
void require_positive(Scalar v, Key key) {
  require_finite(v, key);
  if (!(v > 0.0)) throw InvalidScene(key.text(), "must be positive");
}
/// A count or a power of ten for a message: whole up to 1e15, else three digits ("6.17e+93"),
/// never a conversion that overflows.
std::string approximate_number(Scalar v) {
  char text[32];
  const auto end = std::abs(v) < 1e15
                       ? std::to_chars(text, text + sizeof text, v, std::chars_format::fixed, 0)
                       : std::to_chars(text, text + sizeof text, v, std::chars_format::general, 3);
  return std::string(text, end.ptr);
}

template <class M>
void require_finite_all(const M& m, Key key) {
  if (!m.allFinite()) throw InvalidScene(key.text(), "must be finite numbers");
}

/// `key` is where the field sits: "field", or "field.x" / "field.y" for a vector component.
void check_field(const Field& field, const char* key) {
  struct Check {
    const char* key;
    void operator()(const AffineField& f) const {
      require_finite(f.c, {key, "c"});
      require_finite_all(f.g, {key, "g"});
    }
    void operator()(const QuadraticField& f) const {
      require_finite(f.c, {key, "c"});
      require_finite_all(f.g, {key, "g"});
      require_finite_all(f.H, {key, "H"});
      if (!f.H.isApprox(f.H.transpose(), 0.0))
        throw InvalidScene(Key{key, "H"}.text(), "must be symmetric");
    }
    void operator()(const SineField& f) const {
      require_finite(f.A, {key, "A"});
      require_finite_all(f.k, {key, "k"});
      require_finite(f.p, {key, "p"});
    }
    void operator()(const ExponentialField& f) const {
      require_finite(f.A, {key, "A"});
      require_finite_all(f.k, {key, "k"});
    }
  };
  std::visit(Check{key}, field);
}

/// The fields of the quantity with their keys: one for a gradient, one per component of the
/// divergence's vector field.
struct QuantityFields {
  std::array<const Field*, 3> fields{};
  std::array<const char*, 3> keys{};
  int count = 0;
};
QuantityFields fields_of(const Scene& s) {
  if (const auto* g = std::get_if<Gradient>(&s.quantity)) return {{&g->field}, {"field"}, 1};
  const auto& d = std::get<Divergence>(s.quantity);
  return {{&d.field.x, &d.field.y, &d.field.z}, {"field.x", "field.y", "field.z"}, s.dimension};
}

constexpr const char* kFarReason =
    "lies beyond 1e8 R of the origin: positions are absolute and their round-off would reach the "
    "scale of the support (translate the scene instead)";

void check_quantity(const Scene& s) {
  if (const auto* g = std::get_if<Gradient>(&s.quantity)) {
    check_field(g->field, "field");
    require_finite_all(g->direction, "probes.direction");
    if (s.dimension == 2 && g->direction.z() != 0.0)
      throw InvalidScene("probes.direction", "has two components in 2D");
    if (std::abs(g->direction.norm() - 1.0) > 1e-12)
      throw InvalidScene("probes.direction", "must be a unit vector");
    return;
  }
  const QuantityFields q = fields_of(s);
  for (int c = 0; c < q.count; ++c) check_field(*q.fields[c], q.keys[c]);
}

void check_mesh_wall(const Scene& s) {
  if (s.faces.offset != 0.0)
    throw InvalidScene("faces.offset",
                       "a mesh wall's faces tile each triangle from its vertices; the offset "
                       "applies to the plane only (use 0)");
  if (s.faces.points_per_face > detail::kMaxMeshPointsPerFace)
    throw InvalidScene("faces.points_per_face",
                       "must be between 1 and 4 on a mesh wall (the triangle rules of degree "
                       "1, 3, 5 and 7)");
  if (!std::holds_alternative<PointProbes>(s.probes))
    throw InvalidScene("probes",
                       "a mesh wall has no single normal line: give probes.points or "
                       "probes.segment");
}

void check_wall(const Scene& s) {
  if (std::holds_alternative<MeshSpec>(s.wall)) return check_mesh_wall(s);
  const auto* polygon = std::get_if<PolygonSpec>(&s.wall);
  if (polygon == nullptr) return;
  if (s.faces.offset != 0.0)
    throw InvalidScene("faces.offset",
                       "a polygon wall's faces tile each segment from its vertices; the offset "
                       "applies to the plane only (use 0)");
  if (!std::holds_alternative<PointProbes>(s.probes))
    throw InvalidScene("probes",
                       "a polygon wall has no single normal line: give probes.points or "
                       "probes.segment");
  const Scalar far = kMaxCoordinateOverR * s.kernel.R;
  for (std::size_t v = 0; v < polygon->vertices.size(); ++v) {
    const Vec2& vertex = polygon->vertices[v];
    if (vertex.allFinite() && vertex.cwiseAbs().maxCoeff() <= far) continue;
    const std::string key = "wall.vertices[" + std::to_string(v) + "]";
    require_finite_all(vertex, {key.c_str()});
    throw InvalidScene(key, kFarReason);
  }
}

void check_probes(const Scene& s) {
  if (const auto* n = std::get_if<NormalProbes>(&s.probes)) {
    if (n->d_over_R.empty()) throw InvalidScene("probes.d_over_R", "needs at least one probe");
    for (std::size_t p = 0; p < n->d_over_R.size(); ++p) {
      const Scalar d = n->d_over_R[p];
      if (d >= 0.0 && d <= 1.0) continue;
      const std::string which = "probe " + std::to_string(p) + " ";
      if (!std::isfinite(d))
        throw InvalidScene("probes.d_over_R", which + "must be a finite number");
      throw InvalidScene("probes.d_over_R", which + "must lie in [0, 1]");
    }
    return;
  }
  const auto& points = std::get<PointProbes>(s.probes).points;
  if (points.empty()) throw InvalidScene("probes.points", "needs at least one probe");
  // Positions are absolute: beyond 1e8 R their round-off exceeds 1e-8 R, and a lattice index or
  // a face index would lose its exactness long before a coordinate overflows.
  const Scalar far = kMaxCoordinateOverR * s.kernel.R;
  for (std::size_t p = 0; p < points.size(); ++p) {
    const bool fits_dimension = s.dimension == 3 || points[p].z() == 0.0;
    if (points[p].allFinite() && fits_dimension && points[p].cwiseAbs().maxCoeff() <= far) continue;
    const std::string key = "probes.points[" + std::to_string(p) + "]";
    require_finite_all(points[p], {key.c_str()});
    if (!fits_dimension) throw InvalidScene(key, "has two components in 2D");
    throw InvalidScene(key, kFarReason);
  }
}

void check_faces(const Scene& s) {
  const auto& f = s.faces;
  require_positive(f.R_over_dl, "faces.R_over_dl");
  require_finite(f.offset, "faces.offset");
  if (f.points_per_face < 1 || f.points_per_face > 64)
    throw InvalidScene("faces.points_per_face", "must be between 1 and 64");
}

void check_particles(const Scene& s, const Limits& limits) {
  const auto& p = s.particles;
  require_positive(p.R_over_dx, "particles.R_over_dx");
  require_finite_all(p.offset.head(s.dimension), "particles.offset");
  const auto& dis = p.disorder;
  require_finite(dis.sigma, "particles.disorder.sigma");
  if (dis.sigma < 0.0) throw InvalidScene("particles.disorder.sigma", "must be >= 0");
  if (detail::disorder_sigma_over_R(s) > 1.0)
    throw InvalidScene("particles.disorder.sigma", "must not exceed the support radius R");
  if (dis.realizations < 1) throw InvalidScene("particles.disorder.realizations", "must be >= 1");
  if (dis.realizations > limits.max_realizations)
    throw InvalidScene("particles.disorder.realizations",
                       "exceeds the limit of " + std::to_string(limits.max_realizations));
}

/// Calls f(p, x) for each probe p at x in units of R.
template <class F>
void for_each_probe(const Scene& s, const F& f) {
  if (const auto* n = std::get_if<NormalProbes>(&s.probes)) {
    for (std::size_t p = 0; p < n->d_over_R.size(); ++p) f(p, Vec3(n->d_over_R[p], 0.0, 0.0));
  } else {
    const auto& points = std::get<PointProbes>(s.probes).points;
    for (std::size_t p = 0; p < points.size(); ++p) f(p, Vec3(points[p] / s.kernel.R));
  }
}

/// Lattice sites a fluid sum may generate, to refuse a scene before any work: for probes on
/// the plane's normal line the bounding box of their supports (widened by the disorder's
/// reach) on the fluid side, for points a disc per probe; one site of slack on every side.
Scalar estimated_sites(const Scene& s, Scalar reach) {
  const Scalar h = 1.0 / s.particles.R_over_dx;
  if (const auto* n = std::get_if<NormalProbes>(&s.probes)) {
    const auto [lo, hi] = std::minmax_element(n->d_over_R.begin(), n->d_over_R.end());
    const Scalar columns = std::min(*hi + reach, *hi - *lo + 2.0 * reach) / h + 2.0;
    if (s.dimension == 3) return columns * kPi * std::pow(reach / h + 1.5, 2);
    return columns * (2.0 * reach / h + 2.0);
  }
  const Scalar r = reach / h + 1.5;
  return s.dimension == 3 ? 4.0 / 3.0 * kPi * r * r * r : kPi * r * r;
}

/// log of a bound of |phi| over the box [lo, hi] (per axis; the z extent 0 in 2D).
Scalar log_field_bound(const Field& field, const Vec3& lo, const Vec3& hi) {
  const Vec3 b = lo.cwiseAbs().cwiseMax(hi.cwiseAbs());
  struct Bound {
    Vec3 lo, hi, b;
    Scalar operator()(const AffineField& f) const {
      return std::log(std::abs(f.c) + f.g.cwiseAbs().dot(b));
    }
    Scalar operator()(const QuadraticField& f) const {
      return std::log(std::abs(f.c) + f.g.cwiseAbs().dot(b) + 0.5 * b.dot(f.H.cwiseAbs() * b));
    }
    Scalar operator()(const SineField& f) const { return std::log(std::abs(f.A)); }
    Scalar operator()(const ExponentialField& f) const {  // in logs: exp(k.x) may overflow
      Scalar top = 0;
      for (int a = 0; a < 3; ++a) top += std::max(f.k[a] * lo[a], f.k[a] * hi[a]);
      return std::log(std::abs(f.A)) + top;
    }
  };
  return std::visit(Bound{lo, hi, b}, field);
}

}  // namespace

namespace detail {

Scalar disorder_sigma_over_R(const Scene& s) {
  const auto& dis = s.particles.disorder;
  return dis.relative_to == SigmaRelativeTo::R ? dis.sigma : dis.sigma / s.particles.R_over_dx;
}

WallIdentity WallIdentity::of(const Scene& s) {
  return {s.wall, s.kernel.R, s.dimension};
}

bool WallIdentity::same_as(const Scene& s) const {
  if (dimension != s.dimension || wall.index() != s.wall.index()) return false;
  if (const auto* p = std::get_if<PolygonSpec>(&s.wall))
    return R == s.kernel.R && std::get<PolygonSpec>(wall) == *p;
  if (const auto* m = std::get_if<MeshSpec>(&s.wall))
    return R == s.kernel.R && std::get<MeshSpec>(wall) == *m;
  return true;
}

void check_values(const Scene& s, const Limits& limits) {
  if (s.dimension != 2 && s.dimension != 3) throw InvalidScene("dimension", "must be 2 or 3");
  require_positive(s.kernel.R, "kernel.R");
  // Every length is computed in units of R, and every term is a unit term over R.
  if (s.kernel.R < 1e-300 || s.kernel.R > 1e300)
    throw InvalidScene("kernel.R", "must lie in [1e-300, 1e300]: R and 1/R must be representable");
  require_finite(s.origin_along_wall, "origin_along_wall");
  // The combinations this engine version evaluates in 3D, before the values they hold.
  if (s.dimension == 2 && std::holds_alternative<MeshSpec>(s.wall))
    throw InvalidScene("wall.type", "mesh walls are 3D (\"dimension\": 3)");
  if (s.dimension != 2) {
    if (std::holds_alternative<PolygonSpec>(s.wall))
      throw InvalidScene("wall.type", "polygon walls are 2D only in this engine version");
  }
  check_wall(s);
  check_quantity(s);
  check_probes(s);
  check_faces(s);
  check_particles(s, limits);
}

void check_against_geometry(const Scene& s, const WallGeometry& geometry, const Limits& limits) {
  // 1. Point probes in the fluid or on the wall.
  if (std::holds_alternative<PointProbes>(s.probes)) {
    for_each_probe(s, [&](std::size_t p, const Vec3& x) {
      if (geometry.signed_distance(x) < -1e-12)
        throw InvalidScene("probes.points[" + std::to_string(p) + "]", "lies outside the fluid");
    });
  }
  // 2. The caps, before any work: the sites within reach of the supports (with disorder those
  // within R + 8 sigma are generated), and the face points of a support.
  const Scalar reach = 1.0 + kDisorderReachInSigmas * disorder_sigma_over_R(s);
  const Scalar sites = estimated_sites(s, reach);
  if (sites > static_cast<Scalar>(limits.max_particles)) {
    const std::string per = std::holds_alternative<PointProbes>(s.probes) ? " per probe" : "";
    throw InvalidScene("particles.R_over_dx", "needs about " + approximate_number(sites) +
                                                  " particles" + per + ", above the limit of " +
                                                  std::to_string(limits.max_particles));
  }
  for_each_probe(s, [&](std::size_t, const Vec3& x) {
    if (geometry.face_points_bound(1.0 / s.faces.R_over_dl, s.faces.points_per_face, x) >
        static_cast<Scalar>(limits.max_faces))
      throw InvalidScene("faces.R_over_dl",
                         "needs more faces than the limit of " + std::to_string(limits.max_faces));
  });
  // 3. |phi| where the sums and references reach: a polynomial bound over the box of the
  // supports on the fluid side, and for an exponential the exact largest exponent over the
  // fluid in each support (a boundary layer decays into the fluid and would overflow only
  // behind the wall, which nothing reaches). The terms are |phi| / R.
  Vec3 lo = Vec3::Constant(std::numeric_limits<Scalar>::infinity()), hi = -lo;
  for_each_probe(s, [&](std::size_t, const Vec3& x) {
    lo = lo.cwiseMin(x - Vec3::Constant(reach));
    hi = hi.cwiseMax(x + Vec3::Constant(reach));
  });
  if (std::holds_alternative<PlaneWall>(s.wall)) lo.x() = std::max(lo.x(), 0.0);
  if (s.dimension == 2) lo.z() = hi.z() = 0.0;
  const QuantityFields q = fields_of(s);
  for (int c = 0; c < q.count; ++c) {
    const std::string_view key = q.keys[c];
    const Field unit = field_in_units_of(*q.fields[c], s.kernel.R);
    if (const auto* sine = std::get_if<SineField>(&unit)) {
      const Scalar kR = s.dimension == 3 ? sine->k.norm() : sine->k.head<2>().norm();
      if (kR > kMaxOscillationKR)
        throw InvalidScene(std::string(key) + ".k",
                           "|k| R = " + approximate_number(kR) + " exceeds " +
                               approximate_number(kMaxOscillationKR) +
                               ": too many oscillations in the support to resolve");
    }
    if (const auto* layer = std::get_if<ExponentialField>(&unit)) {
      // Component by component first: the norm of a huge k would overflow to infinity.
      const Vec3 k = s.dimension == 3 ? Vec3(layer->k) : Vec3(layer->k.x(), layer->k.y(), 0.0);
      if (k.cwiseAbs().maxCoeff() > kMaxLayerKR || k.norm() > kMaxLayerKR)
        throw InvalidScene(std::string(key) + ".k",
                           "|k| R exceeds " + approximate_number(kMaxLayerKR) +
                               ": a layer thinner than R / " + approximate_number(kMaxLayerKR) +
                               " is beyond the references and every lattice under the "
                               "particle cap");
      if (std::holds_alternative<MeshSpec>(s.wall) && k.norm() > kMaxMeshLayerKR)
        throw InvalidScene(std::string(key) + ".k",
                           "|k| R exceeds " + approximate_number(kMaxMeshLayerKR) +
                               " on a mesh wall: a layer thinner than R / " +
                               approximate_number(kMaxMeshLayerKR) +
                               " is beyond every 3D lattice under the particle cap");
    }
    Scalar log_bound = log_field_bound(unit, lo, hi);
    if (const auto* e = std::get_if<ExponentialField>(&unit)) {
      Scalar top = -std::numeric_limits<Scalar>::infinity();
      for_each_probe(s, [&](std::size_t, const Vec3& x) {
        top = std::max(top, geometry.max_linear_in_ball(x, e->k, reach));
      });
      log_bound = std::log(std::abs(e->A)) + top;
    }
    if (!(log_bound <= std::log(kMaxFieldMagnitude))) {
      throw InvalidScene(
          std::string(key),
          "|phi| reaches " +
              (log_bound < 1e15
                   ? "about 1e" + approximate_number(std::floor(log_bound / std::log(10.0)))
                   : std::string("beyond 1e308")) +
              " within the kernel supports, above the limit of 1e250 (the "
              "sums would overflow)");
    }
    if (!(log_bound - std::log(s.kernel.R) <= std::log(kMaxTermMagnitude)))
      throw InvalidScene("kernel.R",
                         "the terms, of size |phi| / R, would exceed 1e300 for this field");
  }
}

}  // namespace detail

void validate(const Scene& scene, const Limits& limits) {
  detail::check_values(scene, limits);
  const auto geometry = detail::make_geometry(scene, false);
  detail::check_against_geometry(scene, *geometry, limits);
}

std::int64_t particles_in_support(const Scene& scene, Scalar d_over_R) {
  const auto geometry = detail::make_geometry(scene, false);
  const detail::Ball support{Vec3(d_over_R, 0.0, 0.0), 1.0};
  std::int64_t count = 0;
  geometry->visit_site_runs(detail::lattice_of(scene), {&support, 1},
                            [&](std::span<const detail::SiteRun> runs) {
                              for (const detail::SiteRun& run : runs) count += run.count;
                            });
  return count;
}

const char* to_string(Operator op) {
  switch (op) {
    case Operator::plain:
      return "plain";
    case Operator::difference:
      return "difference";
    case Operator::symmetric:
      return "symmetric";
  }
  return "unknown";
}

const char* to_string(SigmaRelativeTo r) {
  return r == SigmaRelativeTo::R ? "R" : "dx";
}

}  // namespace sphbim
