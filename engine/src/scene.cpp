#include "sphbim/scene.hpp"

#include <algorithm>
#include <cmath>
#include <string>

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

void validate_field(const Field& field) {
  struct Check {
    void operator()(const AffineField& f) const {
      require_finite(f.c, "field.c");
      require_finite_all(f.g, "field.g");
    }
    void operator()(const QuadraticField& f) const {
      require_finite(f.c, "field.c");
      require_finite_all(f.g, "field.g");
      require_finite_all(f.H, "field.H");
      if (!f.H.isApprox(f.H.transpose(), 0.0)) throw InvalidScene("field.H", "must be symmetric");
    }
    void operator()(const SineField& f) const {
      require_finite(f.A, "field.A");
      require_finite_all(f.k, "field.k");
      require_finite(f.p, "field.p");
    }
    void operator()(const ExponentialField& f) const {
      require_finite(f.A, "field.A");
      require_finite_all(f.k, "field.k");
    }
  };
  std::visit(Check{}, field);
}

void validate_particles(const Scene& s, const Limits& limits) {
  const auto& p = s.particles;
  require_positive(p.R_over_dx, "particles.R_over_dx");
  require_finite_all(p.offset.head(s.dimension), "particles.offset");
  const auto& dis = p.disorder;
  require_finite(dis.sigma, "particles.disorder.sigma");
  if (dis.sigma < 0.0) throw InvalidScene("particles.disorder.sigma", "must be >= 0");
  if (s.dimension == 3 && dis.sigma > 0.0)
    throw InvalidScene("particles.disorder.sigma",
                       "disorder is not supported in 3D by this engine version (use sigma = 0)");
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
/// the sums reach; b holds the box's half extents (0 for the z of a 2D scene).
Scalar log_field_bound(const Field& field, Scalar x_max, Scalar y_max, int dimension) {
  const Vec3 extent(x_max, y_max, dimension == 3 ? y_max : 0.0);
  struct Bound {
    Vec3 b;
    Scalar operator()(const AffineField& f) const {
      return std::log(std::abs(f.c) + f.g.cwiseAbs().dot(b));
    }
    Scalar operator()(const QuadraticField& f) const {
      return std::log(std::abs(f.c) + f.g.cwiseAbs().dot(b) + 0.5 * b.dot(f.H.cwiseAbs() * b));
    }
    Scalar operator()(const SineField& f) const { return std::log(std::abs(f.A)); }
    Scalar operator()(const ExponentialField& f) const {  // in logs: exp(k.x) may overflow
      return std::log(std::abs(f.A)) + std::max(0.0, f.k[0] * b[0]) + std::abs(f.k[1]) * b[1] +
             std::abs(f.k[2]) * b[2];
    }
  };
  return std::visit(Bound{extent}, field);
}

/// The field must stay finite where the sums reach, and a sine must be resolvable.
void validate_field_range(const Scene& s) {
  const Scalar R = s.kernel.R;
  const Scalar margin = detail::kDisorderReachInSigmas * detail::sigma_absolute(s);
  const Scalar d_max = *std::max_element(s.probes_d_over_R.begin(), s.probes_d_over_R.end()) * R;
  const Scalar log_bound = log_field_bound(s.field, d_max + R + margin, R + margin, s.dimension);
  if (!(log_bound <= std::log(kMaxFieldMagnitude))) {
    throw InvalidScene("field",
                       "|phi| reaches about 1e" +
                           std::to_string(static_cast<long long>(log_bound / std::log(10.0))) +
                           " within the kernel supports, above the limit of 1e250 (the "
                           "sums would overflow)");
  }
  if (const auto* sine = std::get_if<SineField>(&s.field)) {
    const Scalar kR = sine->k.head(s.dimension).norm() * R;
    if (kR > kMaxOscillationKR)
      throw InvalidScene("field.k", "|k| R = " + std::to_string(kR) + " exceeds " +
                                        std::to_string(static_cast<int>(kMaxOscillationKR)) +
                                        ": too many oscillations in the support to resolve");
  }
}

}  // namespace

void validate(const Scene& s, const Limits& limits) {
  if (s.dimension != 2 && s.dimension != 3) throw InvalidScene("dimension", "must be 2 or 3");
  if (s.wall != WallType::plane) throw InvalidScene("wall.type", "only \"plane\" is supported");
  require_positive(s.kernel.R, "kernel.R");
  require_finite(s.origin_along_wall, "origin_along_wall");
  validate_field(s.field);
  if (s.probes_d_over_R.empty()) throw InvalidScene("probes.d_over_R", "needs at least one probe");
  for (std::size_t p = 0; p < s.probes_d_over_R.size(); ++p) {
    const Scalar d = s.probes_d_over_R[p];
    const std::string which = "probe " + std::to_string(p) + " ";
    if (!std::isfinite(d)) throw InvalidScene("probes.d_over_R", which + "must be a finite number");
    if (d < 0.0 || d > 1.0) throw InvalidScene("probes.d_over_R", which + "must lie in [0, 1]");
  }
  validate_particles(s, limits);
  validate_faces(s, limits);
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
