#include "numerics/disorder.hpp"

#include <algorithm>
#include <cmath>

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

void find_cloud_sites(const WallGeometry& geometry, const Lattice& lattice,
                      std::span<const Ball> balls, ParticleCloud& cloud) {
  geometry.site_runs(lattice, balls, cloud.runs);
  cloud.start.clear();
  cloud.sites = 0;
  for (const SiteRun& run : cloud.runs) {
    cloud.start.push_back(cloud.sites);
    cloud.sites += static_cast<std::size_t>(run.count);
  }
}

void displace_cloud(const WallGeometry& geometry, const Lattice& lattice, const DisorderDraw& draw,
                    const std::vector<Field>& fields, ParticleCloud& cloud) {
  const bool three_d = lattice.dimension == 3;
  cloud.x.resize(cloud.sites);
  cloud.y.resize(cloud.sites);
  cloud.z.resize(three_d ? cloud.sites : 0);
  std::size_t j = 0;
  for (const SiteRun& run : cloud.runs) {
    for (std::int64_t n = run.first; n < run.first + run.count; ++n, ++j) {
      // The run's last axis is y in 2D, z in 3D.
      const std::int64_t k = three_d ? run.k : n, m = three_d ? n : 0;
      const Vec3 site(lattice.coordinate(0, run.i), lattice.coordinate(1, k),
                      three_d ? lattice.coordinate(2, m) : 0.0);
      const Vec3 p = displaced(geometry, lattice, draw, run.i, k, m, site);
      cloud.x[j] = p.x();
      cloud.y[j] = p.y();
      if (three_d) cloud.z[j] = p.z();
    }
  }
  // phi_j depends on the particle only: once per realization and field, shared by the probes.
  cloud.phi.resize(fields.size());
  for (std::size_t c = 0; c < fields.size(); ++c) {
    std::vector<Scalar>& phi = cloud.phi[c];
    phi.resize(cloud.size());
    std::visit(
        [&](const auto& f) {
          for (std::size_t i = 0; i < phi.size(); ++i)
            phi[i] = three_d ? f.value(cloud.x[i], cloud.y[i], cloud.z[i])
                             : f.value(cloud.x[i], cloud.y[i]);
        },
        fields[c]);
  }
}

void stretches_within(const Lattice& lattice, const ParticleCloud& cloud, const Vec3& x,
                      Scalar reach, std::vector<Stretch>& out) {
  out.clear();
  const Ball ball{x, reach};
  const bool three_d = lattice.dimension == 3;
  for (std::size_t r = 0; r < cloud.runs.size(); ++r) {
    const SiteRun& run = cloud.runs[r];
    const Scalar u = lattice.coordinate(0, run.i) - x.x();
    Scalar across2 = u * u, half2 = (reach - u) * (reach + u);
    if (three_d) {
      const Scalar v = lattice.coordinate(1, run.k) - x.y();
      across2 += v * v;
      half2 -= v * v;
    }
    if (!(half2 > 0.0)) continue;
    std::int64_t first = 0, last = -1;
    if (!indices_in_ball(lattice, ball, across2, std::sqrt(half2), first, last)) continue;
    first = std::max(first, run.first);
    last = std::min(last, run.first + run.count - 1);
    if (first > last) continue;
    // Most of a run within reach: the whole run, which joins its neighbours into one long
    // stretch (one SIMD loop instead of many short ones; the particles beyond the support
    // weigh 0). A run much longer than the probe's chord keeps only its part.
    if (2 * (last - first + 1) >= run.count) {
      first = run.first;
      last = run.first + run.count - 1;
    }
    const std::size_t offset = cloud.start[r] + static_cast<std::size_t>(first - run.first);
    if (!out.empty() && out.back().offset + static_cast<std::size_t>(out.back().count) == offset) {
      out.back().count += last - first + 1;
    } else {
      out.push_back({offset, last - first + 1});
    }
  }
}

}  // namespace sphbim::detail
