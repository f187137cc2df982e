#include "sphbim/discretization.hpp"

#include <algorithm>
#include <string>

#include "geometry/faces.hpp"
#include "geometry/wall_geometry.hpp"
#include "numerics/disorder.hpp"
#include "pipeline/scene_checks.hpp"

namespace sphbim {
namespace {

/// Probe p in units of R, as the evaluator places it (fill_unit_scene).
Vec3 unit_probe(const Scene& s, std::size_t p) {
  if (const auto* n = std::get_if<NormalProbes>(&s.probes)) return {n->d_over_R[p], 0.0, 0.0};
  return std::get<PointProbes>(s.probes).points[p] / s.kernel.R;
}

/// The sites of the ordered lattice strictly inside the fluid and the unit support of x: the
/// runs the ordered fluid sum walks (along y in 2D, along z in 3D), each site where
/// sum_lattice_run places it.
void ordered_particles(const detail::WallGeometry& geometry, const detail::Lattice& lattice,
                       int dimension, const Vec3& x, std::vector<Vec3>& out) {
  const detail::Ball support{x, 1.0};
  geometry.visit_site_runs(lattice, {&support, 1}, [&](std::span<const detail::SiteRun> runs) {
    for (const detail::SiteRun& run : runs)
      for (std::int64_t n = run.first; n < run.first + run.count; ++n)
        out.push_back(dimension == 2
                          ? Vec3(lattice.coordinate(0, run.i), lattice.coordinate(1, n), 0.0)
                          : Vec3(lattice.coordinate(0, run.i), lattice.coordinate(1, run.k),
                                 lattice.coordinate(2, n)));
  });
}

/// Realization r of the disordered lattice about x, as disordered_terms draws it: the cloud of
/// the sites within R + 8 sigma, displaced by the counter-based draw (a site's particle does not
/// depend on which other sites are drawn), the stretches within reach of x, and of their
/// particles those the disordered sum counts (r^2 < 1, its test).
void disordered_particles(const detail::WallGeometry& geometry, const detail::Lattice& lattice,
                          const Scene& s, Scalar sigma, int realization, const Vec3& x,
                          std::vector<Vec3>& out) {
  const Scalar reach = 1.0 + detail::kDisorderReachInSigmas * sigma;
  const detail::Ball ball{x, reach};
  detail::ParticleCloud cloud;
  detail::find_cloud_sites(geometry, lattice, {&ball, 1}, cloud);
  const detail::DisorderDraw draw{sigma, s.particles.disorder.seed,
                                  static_cast<std::uint64_t>(realization)};
  detail::displace_cloud(geometry, lattice, draw, {}, cloud);
  std::vector<detail::Stretch> stretches;
  detail::stretches_within(lattice, cloud, x, reach, stretches);
  for (const detail::Stretch& stretch : stretches) {
    for (std::int64_t n = 0; n < stretch.count; ++n) {
      const std::size_t j = stretch.offset + static_cast<std::size_t>(n);
      const Vec3 q(cloud.x[j], cloud.y[j], cloud.z.empty() ? 0.0 : cloud.z[j]);
      const Scalar r0 = x.x() - q.x(), r1 = x.y() - q.y(), r2 = x.z() - q.z();
      if (r0 * r0 + r1 * r1 + r2 * r2 < 1.0) out.push_back(q);
    }
  }
}

/// 2D: every face of the lines reaching into the unit support of x and every point of them, as
/// the boundary sum tiles them (face_lines, visit_line_faces); 3D: the points the boundary sum
/// visits (face_points). In units of R.
void faces_about(const detail::WallGeometry& geometry, const detail::FaceLayout& layout,
                 int dimension, const Vec3& x, SceneDiscretization& out) {
  if (dimension == 3) {
    geometry.face_points(layout, x, [&](std::span<const detail::FacePoint> points) {
      for (const detail::FacePoint& p : points)
        out.face_points.push_back({p.position, p.normal_out, p.weight, 0, true});
    });
    return;
  }
  std::vector<detail::FaceLine> lines;
  geometry.face_lines(layout, x, lines);
  const Vec2 x2(x.x(), x.y());
  for (const detail::FaceLine& line : lines) {
    const detail::LineFaces& f = line.faces;
    detail::visit_line_faces(
        f, layout, x2, line.s_lo, line.s_hi,
        [&](Scalar s_start, Scalar s_end) {
          out.faces.push_back(
              {f.origin + s_start * f.tangent, f.origin + s_end * f.tangent, f.normal_out});
        },
        [&](const detail::FacePoint& p, bool inside) {
          out.face_points.push_back({Vec3(p.position.x(), p.position.y(), 0.0),
                                     Vec3(p.normal_out.x(), p.normal_out.y(), 0.0), p.weight,
                                     out.faces.size() - 1, inside});
        });
  }
}

/// From units of R to the scene's lengths (a face point's weight is a length in 2D, an area in
/// 3D).
void scale_to(Scalar R, int dimension, SceneDiscretization& d) {
  const Scalar weight_scale = dimension == 2 ? R : R * R;
  for (Vec3& p : d.particles) p *= R;
  for (DiscreteFace& f : d.faces) f.start *= R, f.end *= R;
  for (FaceQuadraturePoint& q : d.face_points) q.position *= R, q.weight *= weight_scale;
}

/// The 3D wall as triangles: a mesh's own, or the plane's square of side 2R about the foot of
/// the probe x (scene frame), its normal (-1, 0, 0) out of the fluid x > 0.
WallSurface surface_of(const Scene& s, const Vec3& x) {
  if (const auto* mesh = std::get_if<MeshSpec>(&s.wall)) return {mesh->vertices, mesh->triangles};
  const Scalar R = s.kernel.R;
  return {{Vec3(0.0, x.y() - R, x.z() - R), Vec3(0.0, x.y() + R, x.z() - R),
           Vec3(0.0, x.y() + R, x.z() + R), Vec3(0.0, x.y() - R, x.z() + R)},
          {{{0, 3, 2}}, {{0, 2, 1}}}};
}

}  // namespace

std::int64_t SceneDiscretization::face_points_in_support() const {
  return std::count_if(face_points.begin(), face_points.end(),
                       [](const FaceQuadraturePoint& q) { return q.in_support; });
}

std::size_t probe_count(const Scene& scene) {
  if (const auto* n = std::get_if<NormalProbes>(&scene.probes)) return n->d_over_R.size();
  return std::get<PointProbes>(scene.probes).points.size();
}

int realization_count(const Scene& scene) {
  // As the evaluator decides (fill_unit_scene): by sigma in units of R.
  return detail::disorder_sigma_over_R(scene) > 0.0 ? scene.particles.disorder.realizations : 1;
}

SceneDiscretization discretize(const Scene& s, std::size_t probe, int realization,
                               const Limits& limits) {
  // 1. What can be drawn: a valid scene, one of its probes and realizations.
  validate(s, limits);
  SceneDiscretization d;
  d.dimension = s.dimension;
  d.support_radius = s.kernel.R;
  const Scalar sigma = detail::disorder_sigma_over_R(s);
  d.sigma = sigma * s.kernel.R;
  d.realizations = realization_count(s);
  if (probe >= probe_count(s))
    throw InvalidScene("probe", "probe " + std::to_string(probe) +
                                    " does not exist: the scene has " +
                                    std::to_string(probe_count(s)) + " probes (0 to " +
                                    std::to_string(probe_count(s) - 1) + ")");
  if (realization < 0 || realization >= d.realizations)
    throw InvalidScene("realization", "realization " + std::to_string(realization) +
                                          " does not exist: the scene evaluates " +
                                          std::to_string(d.realizations) + " (0 to " +
                                          std::to_string(d.realizations - 1) + ")");
  d.probe = probe;
  d.realization = realization;
  // 2. The evaluator's geometry, lattice and faces, in units of R.
  const auto geometry = detail::make_geometry(s, false);
  const detail::Lattice lattice = detail::lattice_of(s);
  detail::FaceLayout layout;
  detail::update_face_layout(s, layout);
  const Vec3 x = unit_probe(s, probe);
  // 3. The particles and faces about the probe, scaled back to the scene's lengths.
  if (sigma > 0.0) {
    disordered_particles(*geometry, lattice, s, sigma, realization, x, d.particles);
  } else {
    ordered_particles(*geometry, lattice, s.dimension, x, d.particles);
  }
  faces_about(*geometry, layout, s.dimension, x, d);
  scale_to(s.kernel.R, s.dimension, d);
  // 4. The wall and the probes, as the scene gives them.
  if (s.dimension == 3) {
    d.surface = surface_of(s, x * s.kernel.R);
  } else if (const auto* p = std::get_if<PolygonSpec>(&s.wall)) {
    d.wall = {p->vertices, p->closed};
  } else {
    d.wall = {{Vec2(0.0, s.kernel.R), Vec2(0.0, -s.kernel.R)}, false};
  }
  if (const auto* n = std::get_if<NormalProbes>(&s.probes)) {
    for (const Scalar d_over_R : n->d_over_R)
      d.probes.emplace_back(d_over_R * s.kernel.R, 0.0, 0.0);
  } else {
    d.probes = std::get<PointProbes>(s.probes).points;
  }
  return d;
}

}  // namespace sphbim
