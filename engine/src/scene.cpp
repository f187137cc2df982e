#include "sphbim/scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "general_wall.hpp"
#include "scene_geometry.hpp"

namespace sphbim {
namespace {

void require_finite(Scalar v, const std::string& key) {
  if (!std::isfinite(v)) throw InvalidScene(key, "must be a finite number");
}
void require_positive(Scalar v, const std::string& key) {
  require_finite(v, key);
  if (!(v > 0.0)) throw InvalidScene(key, "must be positive");
}
template <class M>
void require_finite_all(const M& m, const std::string& key) {
  if (!m.allFinite()) throw InvalidScene(key, "must be finite numbers");
}

/// `key` is where the field sits: "field", or "field.x" / "field.y" for a vector component.
void validate_field(const Field& field, const std::string& key = "field") {
  struct Check {
    const std::string& key;
    void operator()(const AffineField& f) const {
      require_finite(f.c, key + ".c");
      require_finite_all(f.g, key + ".g");
    }
    void operator()(const QuadraticField& f) const {
      require_finite(f.c, key + ".c");
      require_finite_all(f.g, key + ".g");
      require_finite_all(f.H, key + ".H");
      if (!f.H.isApprox(f.H.transpose(), 0.0)) throw InvalidScene(key + ".H", "must be symmetric");
    }
    void operator()(const SineField& f) const {
      require_finite(f.A, key + ".A");
      require_finite_all(f.k, key + ".k");
      require_finite(f.p, key + ".p");
    }
    void operator()(const ExponentialField& f) const {
      require_finite(f.A, key + ".A");
      require_finite_all(f.k, key + ".k");
    }
  };
  std::visit(Check{key}, field);
}

void validate_particles(const Scene& s, const Limits& limits) {
  const auto& p = s.particles;
  require_positive(p.R_over_dx, "particles.R_over_dx");
  require_finite_all(p.offset.head(s.dimension), "particles.offset");
  const auto& dis = p.disorder;
  require_finite(dis.sigma, "particles.disorder.sigma");
  if (dis.sigma < 0.0) throw InvalidScene("particles.disorder.sigma", "must be >= 0");
  if (detail::sigma_absolute(s) > s.kernel.R)
    throw InvalidScene("particles.disorder.sigma", "must not exceed the support radius R");
  if (dis.realizations < 1) throw InvalidScene("particles.disorder.realizations", "must be >= 1");
  if (dis.realizations > limits.max_realizations)
    throw InvalidScene("particles.disorder.realizations",
                       "exceeds the limit of " + std::to_string(limits.max_realizations));
  // Refuse before any work: the sites one realization would generate around all probes.
  const auto [lo, hi] = std::minmax_element(s.probes_d_over_R.begin(), s.probes_d_over_R.end());
  const Scalar margin = detail::kDisorderReachInSigmas * detail::sigma_absolute(s);
  const Scalar sites = detail::estimate_cloud_sites(detail::lattice_of(s), s.kernel.R,
                                                    *lo * s.kernel.R, *hi * s.kernel.R, margin);
  if (sites > static_cast<Scalar>(limits.max_particles))
    throw InvalidScene("particles.R_over_dx", "needs about " +
                                                  std::to_string(static_cast<long long>(sites)) +
                                                  " particles, above the limit of " +
                                                  std::to_string(limits.max_particles));
}

void validate_faces(const Scene& s, const Limits& limits) {
  const auto& f = s.faces;
  require_positive(f.R_over_dl, "faces.R_over_dl");
  require_finite(f.offset, "faces.offset");
  if (f.points_per_face < 1 || f.points_per_face > 64)
    throw InvalidScene("faces.points_per_face", "must be between 1 and 64");
  // Face points within reach of the probe: a chord of 2R in 2D, a disk of radius R in 3D.
  const Scalar per_side = (2.0 * f.R_over_dl + 2.0) * f.points_per_face;
  const Scalar points = s.dimension == 3 ? per_side * per_side : per_side;
  if (points > static_cast<Scalar>(limits.max_faces))
    throw InvalidScene("faces.R_over_dl",
                       "needs more faces than the limit of " + std::to_string(limits.max_faces));
}

/// log of a bound of |phi| over the box [0, x_max] x [-y_max, y_max] (x [-y_max, y_max] in 3D)
/// the sums reach, or [-x_max, x_max] x ... when `x_signed`; b holds the box's half extents
/// (0 for the z of a 2D scene).
Scalar log_field_bound(const Field& field, Scalar x_max, Scalar y_max, int dimension,
                       bool x_signed = false) {
  const Vec3 extent(x_max, y_max, dimension == 3 ? y_max : 0.0);
  struct Bound {
    Vec3 b;
    bool x_signed;
    Scalar operator()(const AffineField& f) const {
      return std::log(std::abs(f.c) + f.g.cwiseAbs().dot(b));
    }
    Scalar operator()(const QuadraticField& f) const {
      return std::log(std::abs(f.c) + f.g.cwiseAbs().dot(b) + 0.5 * b.dot(f.H.cwiseAbs() * b));
    }
    Scalar operator()(const SineField& f) const { return std::log(std::abs(f.A)); }
    Scalar operator()(const ExponentialField& f) const {  // in logs: exp(k.x) may overflow
      const Scalar kx = x_signed ? std::abs(f.k[0]) * b[0] : std::max(0.0, f.k[0] * b[0]);
      return std::log(std::abs(f.A)) + kx + std::abs(f.k[1]) * b[1] +
             std::abs(f.k[2]) * b[2];
    }
  };
  return std::visit(Bound{extent, x_signed}, field);
}

/// A field must stay finite where the sums reach, and a sine must be resolvable. `key` names
/// the field ("field", "field.x", "field.y").
void validate_field_range(const Field& field, const std::string& key, Scalar log_bound, Scalar R,
                          int dimension) {
  if (!(log_bound <= std::log(kMaxFieldMagnitude))) {
    throw InvalidScene(key,
                       "|phi| reaches about 1e" +
                           std::to_string(static_cast<long long>(log_bound / std::log(10.0))) +
                           " within the kernel supports, above the limit of 1e250 (the "
                           "sums would overflow)");
  }
  if (const auto* sine = std::get_if<SineField>(&field)) {
    const Scalar kR = sine->k.head(dimension).norm() * R;
    if (kR > kMaxOscillationKR)
      throw InvalidScene(key + ".k", "|k| R = " + std::to_string(kR) + " exceeds " +
                                         std::to_string(static_cast<int>(kMaxOscillationKR)) +
                                         ": too many oscillations in the support to resolve");
  }
}

void validate_field_range(const Scene& s) {
  const Scalar R = s.kernel.R;
  const Scalar margin = detail::kDisorderReachInSigmas * detail::sigma_absolute(s);
  const Scalar d_max = *std::max_element(s.probes_d_over_R.begin(), s.probes_d_over_R.end()) * R;
  validate_field_range(s.field, "field",
                       log_field_bound(s.field, d_max + R + margin, R + margin, s.dimension), R,
                       s.dimension);
}

/// Name of the scene key that sends a scene to the general path, for refusals.
std::string general_path_key(const Scene& s) {
  if (s.wall == WallType::polygon) return "wall.type";
  if (!s.probe_points.empty()) return "probes.points";
  if (s.quantity == Quantity::divergence) return "quantity";
  return "probes.direction";
}

/// Scenes beyond the plane's fast path (detail::uses_general_path): 2D, ordered lattice, probes
/// in the fluid, sizes within the limits.
void validate_general(const Scene& s, const Limits& limits) {
  const Scalar R = s.kernel.R;
  if (s.dimension != 2)
    throw InvalidScene(general_path_key(s),
                       "polygon walls, point probes, a direction and the divergence are 2D only "
                       "in this engine version");
  const auto& dis = s.particles.disorder;
  if (dis.sigma < 0.0) throw InvalidScene("particles.disorder.sigma", "must be >= 0");
  if (detail::sigma_absolute(s) > R)
    throw InvalidScene("particles.disorder.sigma", "must not exceed the support radius R");
  if (dis.realizations < 1) throw InvalidScene("particles.disorder.realizations", "must be >= 1");
  if (dis.realizations > limits.max_realizations)
    throw InvalidScene("particles.disorder.realizations",
                       "exceeds the limit of " + std::to_string(limits.max_realizations));
  require_finite_all(s.direction, "probes.direction");
  if (std::abs(s.direction.norm() - 1.0) > 1e-12)
    throw InvalidScene("probes.direction", "must be a unit vector");
  if (s.wall == WallType::polygon) {
    if (s.faces.offset != 0.0)
      throw InvalidScene("faces.offset",
                         "a polygon wall's faces tile each segment from its vertices; the "
                         "offset applies to the plane only (use 0)");
    if (s.probe_points.empty())
      throw InvalidScene("probes",
                         "a polygon wall has no single normal line: give probes.points or "
                         "probes.segment");
  }
  // Positions are absolute: beyond 1e8 R their round-off exceeds 1e-8 R, and a lattice index
  // or a face index would lose its exactness long before a coordinate overflows.
  const Scalar far = kMaxCoordinateOverR * R;
  const std::string far_reason =
      "lies beyond 1e8 R of the origin: positions are absolute and their round-off would "
      "reach the scale of the support (translate the scene instead)";
  if (s.wall == WallType::polygon) {
    for (std::size_t v = 0; v < s.polygon.vertices.size(); ++v) {
      const std::string key = "wall.vertices[" + std::to_string(v) + "]";
      require_finite_all(s.polygon.vertices[v], key);
      if (s.polygon.vertices[v].cwiseAbs().maxCoeff() > far) throw InvalidScene(key, far_reason);
    }
  }
  const PolygonWall wall = detail::wall_of(s);  // refuses a bad polygon, keys under "wall"
  Vec2 extent = Vec2::Zero();
  const auto points = detail::probe_positions(s);
  for (std::size_t p = 0; p < points.size(); ++p) {
    const std::string key = "probes.points[" + std::to_string(p) + "]";
    require_finite_all(points[p], key);
    if (points[p].cwiseAbs().maxCoeff() > far) throw InvalidScene(key, far_reason);
    if (wall.signed_distance(points[p]) < -1e-12 * R)
      throw InvalidScene(key, "lies outside the fluid");
    extent = extent.cwiseMax(points[p].cwiseAbs());
  }
  // Limits before any work: a disc of lattice sites, and the face points of every piece.
  // With disorder the sites within R + 8 sigma are generated.
  const Scalar reach_over_dx = s.particles.R_over_dx *
                                   (1.0 + detail::kDisorderReachInSigmas * detail::sigma_absolute(s) / R) +
                               1.5;
  const Scalar per_probe = kPi * reach_over_dx * reach_over_dx;
  if (per_probe > static_cast<Scalar>(limits.max_particles))
    throw InvalidScene("particles.R_over_dx",
                       "needs about " + std::to_string(static_cast<long long>(per_probe)) +
                           " particles per probe, above the limit of " +
                           std::to_string(limits.max_particles));
  const Scalar dl = R / s.faces.R_over_dl;
  Scalar face_points = 0;
  for (const WallPiece& piece : wall.pieces()) {
    const Scalar chord = std::min(2.0 * R, piece.hi - piece.lo);
    face_points += (chord / dl + 2.0) * s.faces.points_per_face;
  }
  if (face_points > static_cast<Scalar>(limits.max_faces))
    throw InvalidScene("faces.R_over_dl",
                       "needs more faces than the limit of " + std::to_string(limits.max_faces));
  // |phi| where the sums reach: a polynomial bound over the box of the supports, and for an
  // exponential the exact largest exponent over the fluid in each support (a boundary layer
  // decays into the fluid and would overflow only behind the wall, which nothing reaches).
  const Scalar xm = extent.x() + R, ym = extent.y() + R;
  auto check = [&](const Field& field, const std::string& key) {
    Scalar log_bound = log_field_bound(field, xm, ym, 2, true);
    if (const auto* e = std::get_if<ExponentialField>(&field)) {
      std::vector<detail::PieceInSupport> near;
      Scalar top = -std::numeric_limits<Scalar>::infinity();
      for (const Vec2& x : points) {
        detail::pieces_in_support(wall, x, R, near);
        top = std::max(top, detail::max_linear_over_fluid_support(wall, near, x, R, e->k.head<2>()));
      }
      log_bound = std::log(std::abs(e->A)) + top;
    }
    validate_field_range(field, key, log_bound, R, 2);
  };
  if (s.quantity == Quantity::divergence) {
    validate_field(s.vector_field.x, "field.x");
    validate_field(s.vector_field.y, "field.y");
    check(s.vector_field.x, "field.x");
    check(s.vector_field.y, "field.y");
  } else {
    check(s.field, "field");
  }
}

}  // namespace

void validate(const Scene& s, const Limits& limits) {
  if (s.dimension != 2 && s.dimension != 3) throw InvalidScene("dimension", "must be 2 or 3");
  require_positive(s.kernel.R, "kernel.R");
  require_finite(s.origin_along_wall, "origin_along_wall");
  validate_field(s.field);
  if (s.probe_points.empty()) {
    if (s.probes_d_over_R.empty())
      throw InvalidScene("probes.d_over_R", "needs at least one probe");
    for (std::size_t p = 0; p < s.probes_d_over_R.size(); ++p) {
      const Scalar d = s.probes_d_over_R[p];
      const std::string which = "probe " + std::to_string(p) + " ";
      if (!std::isfinite(d))
        throw InvalidScene("probes.d_over_R", which + "must be a finite number");
      if (d < 0.0 || d > 1.0) throw InvalidScene("probes.d_over_R", which + "must lie in [0, 1]");
    }
  }
  validate_faces(s, limits);
  if (detail::uses_general_path(s)) {
    require_positive(s.particles.R_over_dx, "particles.R_over_dx");
    require_finite_all(s.particles.offset.head(s.dimension), "particles.offset");
    require_finite(s.particles.disorder.sigma, "particles.disorder.sigma");
    validate_general(s, limits);
    return;
  }
  validate_particles(s, limits);
  validate_field_range(s);
}

std::int64_t particles_in_support(const Scene& scene, Scalar d_over_R) {
  return detail::count_sites_in_support(detail::lattice_of(scene), scene.kernel.R,
                                        d_over_R * scene.kernel.R);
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
