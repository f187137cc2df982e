#include "lattice.hpp"

namespace sphbim::detail {

void generate_cloud(const LatticeGeometry& lattice, Scalar R, Scalar d_lo, Scalar d_hi,
                    const DisorderDraw& draw, ParticleCloud& cloud) {
  cloud.clear();
  const Scalar reach = R + draw.margin;
  std::int64_t i_first = 0, i_last = -1;
  lattice.column_range(d_lo, d_hi, reach, i_first, i_last);
  for (std::int64_t i = i_first; i <= i_last; ++i) {
    const Scalar xs = lattice.x(i);
    const Scalar gap = std::max({0.0, d_lo - xs, xs - d_hi});
    if (gap >= reach) continue;
    const Scalar half_height = std::sqrt((reach - gap) * (reach + gap));
    std::int64_t k_first = 0, k_last = -1;
    lattice.row_range(half_height, k_first, k_last);
    cloud.site_x.push_back(xs);
    cloud.column_start.push_back(cloud.x.size());
    for (std::int64_t k = k_first; k <= k_last; ++k) {
      if (lattice.dimension == 3) {
        // The layers of this row within reach: a disk of radius reach about the probe line.
        const Scalar y = lattice.y(k), h2 = (half_height - std::abs(y)) * (half_height + std::abs(y));
        if (!(h2 >= 0.0)) continue;
        std::int64_t m_first = 0, m_last = -1;
        lattice.layer_range(std::sqrt(h2), m_first, m_last);
        for (std::int64_t m = m_first; m <= m_last; ++m) {
          SiteRandom random(draw.seed, draw.realization, i, k, m);
          const Scalar ey = random.normal(), ez = random.normal();
          Scalar xp = xs + draw.sigma * random.normal();
          while (!(xp > 0.0)) xp = xs + draw.sigma * random.normal();  // redrawn into the fluid
          cloud.x.push_back(xp);
          cloud.y.push_back(y + draw.sigma * ey);
          cloud.z.push_back(lattice.z(m) + draw.sigma * ez);
        }
        continue;
      }
      SiteRandom random(draw.seed, draw.realization, i, k);
      const Scalar ey = random.normal();
      Scalar xp = xs + draw.sigma * random.normal();
      while (!(xp > 0.0)) xp = xs + draw.sigma * random.normal();  // redrawn into the fluid
      cloud.x.push_back(xp);
      cloud.y.push_back(lattice.y(k) + draw.sigma * ey);
    }
  }
  cloud.column_start.push_back(cloud.x.size());
}

namespace {

/// Sites of the rows k in [k_first, k_last] (and, in 3D, their layers) strictly inside the
/// support of the probe, for the column at distance rx from it.
std::int64_t count_column(const LatticeGeometry& lattice, Scalar R, Scalar rx) {
  std::int64_t k_first = 0, k_last = -1, count = 0;
  const Scalar R2 = R * R;
  lattice.row_range(std::sqrt((R - rx) * (R + rx)), k_first, k_last);
  for (std::int64_t k = k_first; k <= k_last; ++k) {
    const Scalar y = lattice.y(k), rho2 = rx * rx + y * y;
    if (lattice.dimension == 2) {
      count += rho2 < R2 ? 1 : 0;
      continue;
    }
    if (rho2 >= R2) continue;
    std::int64_t m_first = 0, m_last = -1;
    lattice.layer_range(std::sqrt(R2 - rho2), m_first, m_last);
    for (std::int64_t m = m_first; m <= m_last; ++m) {
      const Scalar z = lattice.z(m);
      count += rho2 + z * z < R2 ? 1 : 0;
    }
  }
  return count;
}

}  // namespace

std::int64_t count_sites_in_support(const LatticeGeometry& lattice, Scalar R, Scalar d) {
  std::int64_t i_first = 0, i_last = -1, count = 0;
  lattice.column_range(d, d, R, i_first, i_last);
  for (std::int64_t i = i_first; i <= i_last; ++i) {
    const Scalar rx = d - lattice.x(i);
    if (std::abs(rx) < R) count += count_column(lattice, R, rx);
  }
  return count;
}

Scalar estimate_cloud_sites(const LatticeGeometry& lattice, Scalar R, Scalar d_lo, Scalar d_hi,
                            Scalar margin) {
  // Bounding box of the region, plus one row and column of slack on every side.
  const Scalar reach = R + margin;
  const Scalar columns = (std::min(d_hi + reach, d_hi - d_lo + 2.0 * reach)) / lattice.dx + 2.0;
  const Scalar rows = 2.0 * reach / lattice.dx + 2.0;
  // 3D: each column's sites lie in a disk of radius reach, plus one site of slack around it.
  if (lattice.dimension == 3) return columns * kPi * std::pow(reach / lattice.dx + 1.5, 2);
  return columns * rows;
}

}  // namespace sphbim::detail
