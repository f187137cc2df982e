#include "numerics/disorder.hpp"

namespace sphbim::detail {

Vec3 displaced(const WallGeometry& geometry, const Lattice& lattice, const DisorderDraw& draw,
               std::int64_t i, std::int64_t k, std::int64_t m, const Vec3& site) {
  const bool three_d = lattice.dimension == 3;
  SiteRandom random = three_d ? SiteRandom(draw.seed, draw.realization, i, k, m)
                              : SiteRandom(draw.seed, draw.realization, i, k);
  auto draw_all = [&] {
    Vec3 p = site;
    p.y() += draw.sigma * random.normal();
    if (three_d) p.z() += draw.sigma * random.normal();
    p.x() += draw.sigma * random.normal();
    return p;
  };
  Vec3 p = draw_all();
  const bool half_space = geometry.is_half_space();
  for (int draws = 1; !geometry.contains(p); ++draws) {
    if (draws == kMaxDraws) return site;
    if (half_space) {
      p.x() = site.x() + draw.sigma * random.normal();
    } else {
      p = draw_all();
    }
  }
  return p;
}

void generate_cloud(const WallGeometry& geometry, const Lattice& lattice,
                    const std::vector<Ball>& balls, const DisorderDraw& draw,
                    const std::vector<Field>& fields, ParticleCloud& cloud) {
  geometry.site_runs(lattice, balls, cloud.runs);
  cloud.start.clear();
  cloud.x.clear();
  cloud.y.clear();
  cloud.z.clear();
  const bool three_d = lattice.dimension == 3;
  for (const SiteRun& run : cloud.runs) {
    cloud.start.push_back(cloud.x.size());
    for (std::int64_t n = run.first; n < run.first + run.count; ++n) {
      // The run's last axis is y in 2D, z in 3D.
      const std::int64_t k = three_d ? run.k : n, m = three_d ? n : 0;
      const Vec3 site(lattice.coordinate(0, run.i), lattice.coordinate(1, k),
                      three_d ? lattice.coordinate(2, m) : 0.0);
      const Vec3 p = displaced(geometry, lattice, draw, run.i, k, m, site);
      cloud.x.push_back(p.x());
      cloud.y.push_back(p.y());
      if (three_d) cloud.z.push_back(p.z());
    }
  }
  // phi_j depends on the particle only: once per realization and field, shared by the probes.
  cloud.phi.resize(fields.size());
  for (std::size_t c = 0; c < fields.size(); ++c) {
    std::vector<Scalar>& phi = cloud.phi[c];
    phi.resize(cloud.size());
    std::visit(
        [&](const auto& f) {
          for (std::size_t j = 0; j < phi.size(); ++j)
            phi[j] = three_d ? f.value(cloud.x[j], cloud.y[j], cloud.z[j])
                             : f.value(cloud.x[j], cloud.y[j]);
        },
        fields[c]);
  }
}

}  // namespace sphbim::detail
