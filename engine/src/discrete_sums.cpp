#include "discrete_sums.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "dispatch.hpp"
#include "sphbim/quadrature.hpp"

namespace sphbim::detail {
namespace {

/// Sites [first, last] of one lattice line strictly inside the support, `coordinate(n)` being
/// the site's coordinate along the line and `across2` the squared distance of the line from
/// the probe (rx^2 for a column in 2D, rx^2 + y^2 for a row in 3D): only the two end sites can
/// sit on the support's edge.
template <class Coordinate>
std::int64_t sites_inside(std::int64_t first, std::int64_t last, Scalar across2, Scalar R,
                          Coordinate coordinate) {
  if (last < first) return 0;
  auto inside = [&](std::int64_t n) {
    const Scalar t = coordinate(n);
    return across2 + t * t < R * R;
  };
  std::int64_t n = last - first + 1;
  if (!inside(first)) --n;
  if (last != first && !inside(last)) --n;
  return n;
}

template <class K, class F, class C>
DiscreteSample fluid_ordered(const K& kernel, const F& field, const LatticeGeometry& lattice,
                             Scalar d) {
  const Scalar R = kernel.support_radius();
  const Scalar phi_i = field.value(d, 0.0);
  std::int64_t i_first = 0, i_last = -1, count = 0;
  lattice.column_range(d, d, R, i_first, i_last);
  // Each column is summed plainly (at most 2 R/dx terms, in SIMD lanes), the columns with
  // compensation: the error stays near eps however many columns (R/dx = 4096: 10^7 particles).
  CompensatedSum<Scalar> total;
  for (std::int64_t i = i_first; i <= i_last; ++i) {
    const Scalar x = lattice.x(i);
    const Scalar rx = d - x;  // (x_i - x_j) . e_x
    if (std::abs(rx) >= R) continue;
    std::int64_t k_first = 0, k_last = -1;
    lattice.row_range(std::sqrt((R - rx) * (R + rx)), k_first, k_last);
    const std::int64_t rows = k_last - k_first + 1;
    Scalar column = 0;
#pragma omp simd reduction(+ : column)
    for (std::int64_t n = 0; n < rows; ++n) {
      const Scalar y = lattice.y(k_first + n);
      const Scalar phi_j = field.value(x, y);
      column += C::apply(phi_j, phi_i) * kernel.grad_factor(std::sqrt(rx * rx + y * y));
    }
    total.add(column * rx);
    count +=
        sites_inside(k_first, k_last, rx * rx, R, [&](std::int64_t k) { return lattice.y(k); });
  }
  return {total.value() * lattice.dx * lattice.dx, count};
}

/// 3D: column by column (x = const), row by row (y = const) with the exact range of layers in
/// the support, each line summed in SIMD lanes, the lines with compensation (R/dx = 128:
/// 4.4e6 particles in 2.6e4 lines). Nothing is stored: the sites are streamed.
template <class K, class F, class C>
DiscreteSample fluid_ordered_3d(const K& kernel, const F& field, const LatticeGeometry& lattice,
                                Scalar d) {
  const Scalar R = kernel.support_radius();
  const Scalar phi_i = field.value(d, 0.0, 0.0);
  std::int64_t i_first = 0, i_last = -1, count = 0;
  lattice.column_range(d, d, R, i_first, i_last);
  CompensatedSum<Scalar> total;
  for (std::int64_t i = i_first; i <= i_last; ++i) {
    const Scalar x = lattice.x(i);
    const Scalar rx = d - x;  // (x_i - x_j) . e_x
    if (std::abs(rx) >= R) continue;
    const Scalar disk2 = (R - rx) * (R + rx);  // squared radius of the column's disk, exact near R
    std::int64_t k_first = 0, k_last = -1;
    lattice.row_range(std::sqrt(disk2), k_first, k_last);
    for (std::int64_t k = k_first; k <= k_last; ++k) {
      const Scalar y = lattice.y(k);
      const Scalar rest2 = disk2 - y * y;
      if (!(rest2 > 0.0)) continue;  // a row on the disk's edge holds no site inside
      std::int64_t m_first = 0, m_last = -1;
      lattice.layer_range(std::sqrt(rest2), m_first, m_last);
      const Scalar rxy2 = rx * rx + y * y;
      const std::int64_t layers = m_last - m_first + 1;
      Scalar line = 0;
#pragma omp simd reduction(+ : line)
      for (std::int64_t n = 0; n < layers; ++n) {
        const Scalar z = lattice.z(m_first + n);
        line += C::apply(field.value(x, y, z), phi_i) * kernel.grad_factor(std::sqrt(rxy2 + z * z));
      }
      total.add(line * rx);
      count += sites_inside(m_first, m_last, rxy2, R, [&](std::int64_t m) { return lattice.z(m); });
    }
  }
  const Scalar dx = lattice.dx;
  return {total.value() * dx * dx * dx, count};
}

template <class K, class F, class C>
void fluid_disordered(const K& kernel, const F& field, const LatticeGeometry& lattice,
                      const std::vector<Scalar>& d, DisorderDraw draw, int realizations,
                      ParticleCloud& cloud, std::vector<DiscreteSample>& out,
                      std::int64_t& particles_generated) {
  const Scalar R = kernel.support_radius(), R2 = R * R;
  const Scalar reach = R + draw.margin;
  const auto [d_lo, d_hi] = std::minmax_element(d.begin(), d.end());
  // phi_j depends on the particle only; computed once per realization, shared by the probes.
  std::vector<Scalar> phi;
  out.assign(static_cast<std::size_t>(realizations) * d.size(), DiscreteSample{});
  for (int r = 0; r < realizations; ++r) {
    draw.realization = static_cast<std::uint64_t>(r);
    generate_cloud(lattice, R, *d_lo, *d_hi, draw, cloud);
    particles_generated += static_cast<std::int64_t>(cloud.x.size());
    phi.resize(cloud.x.size());
    const bool three_d = lattice.dimension == 3;
    for (std::size_t j = 0; j < phi.size(); ++j)
      phi[j] = three_d ? field.value(cloud.x[j], cloud.y[j], cloud.z[j])
                       : field.value(cloud.x[j], cloud.y[j]);
    for (std::size_t p = 0; p < d.size(); ++p) {
      const Scalar dp = d[p];
      const Scalar phi_i = three_d ? field.value(dp, 0.0, 0.0) : field.value(dp, 0.0);
      // The columns within reach of this probe are one contiguous run of particles (columns
      // are stored in increasing x): one long SIMD loop instead of many short ones.
      const auto& sx = cloud.site_x;
      const std::size_t c_first =
          static_cast<std::size_t>(std::lower_bound(sx.begin(), sx.end(), dp - reach) - sx.begin());
      const std::size_t c_last =
          static_cast<std::size_t>(std::upper_bound(sx.begin(), sx.end(), dp + reach) - sx.begin());
      const auto j_first = static_cast<std::int64_t>(cloud.column_start[c_first]);
      const auto j_end = static_cast<std::int64_t>(cloud.column_start[c_last]);
      const Scalar* xs = cloud.x.data();
      const Scalar* ys = cloud.y.data();
      const Scalar* zs = three_d ? cloud.z.data() : nullptr;
      const Scalar* phis = phi.data();
      // Blocks summed in SIMD lanes, the blocks with compensation (as the ordered columns).
      CompensatedSum<Scalar> total;
      std::int64_t count = 0;
      constexpr std::int64_t kBlock = 2048;
      for (std::int64_t jb = j_first; jb < j_end; jb += kBlock) {
        const std::int64_t jb_end = std::min(jb + kBlock, j_end);
        Scalar block = 0;
        std::int64_t inside = 0;
        // One loop for both dimensions; the z term is compiled in only for 3D.
        auto sum_block = [&](auto dimension) {
#pragma omp simd reduction(+ : block, inside)
          for (std::int64_t j = jb; j < jb_end; ++j) {
            const Scalar rx = dp - xs[j], y = ys[j];
            Scalar r2 = rx * rx + y * y;
            if constexpr (decltype(dimension)::value == 3) r2 += zs[j] * zs[j];
            block += C::apply(phis[j], phi_i) * kernel.grad_factor(std::sqrt(r2)) * rx;
            inside += r2 < R2 ? 1 : 0;
          }
        };
        if (three_d) {
          sum_block(std::integral_constant<int, 3>{});
        } else {
          sum_block(std::integral_constant<int, 2>{});
        }
        total.add(block);
        count += inside;
      }
      const Scalar volume = three_d ? lattice.dx * lattice.dx * lattice.dx : lattice.dx * lattice.dx;
      out[static_cast<std::size_t>(r) * d.size() + p] = {total.value() * volume, count};
    }
  }
}

template <class K, class F, class C>
DiscreteSample boundary(const K& kernel, const F& field, const FaceGeometry& faces, Scalar d) {
  const Scalar R = kernel.support_radius();
  if (d >= R) return {0.0, 0};
  const Scalar phi_i = field.value(d, 0.0);
  const Scalar half_chord = std::sqrt((R - d) * (R + d));
  const GaussRule rule = gauss_legendre(faces.points_per_face);
  const Scalar half = 0.5 * faces.dl;
  const auto k_first =
      static_cast<std::int64_t>(std::floor((-half_chord - half) / faces.dl - faces.offset));
  const auto k_last =
      static_cast<std::int64_t>(std::ceil((half_chord + half) / faces.dl - faces.offset));
  CompensatedSum<Scalar> total;
  std::int64_t count = 0;
  for (std::int64_t k = k_first; k <= k_last; ++k) {
    const Scalar centre = (static_cast<Scalar>(k) + faces.offset) * faces.dl;
    for (std::size_t q = 0; q < rule.nodes.size(); ++q) {
      const Scalar y = centre + half * rule.nodes[q];
      const Scalar r = std::sqrt(d * d + y * y);
      if (r >= R) continue;
      const Scalar phi_s = field.value(0.0, y);
      total.add(C::apply(phi_s, phi_i) * kernel.W(r) * half * rule.weights[q]);
      ++count;
    }
  }
  return {-total.value(), count};  // n_s = -e_x
}

/// Face range [first, last] whose faces (side dl, centres (k + offset) dl) reach |t| < half_width.
void face_range(const FaceGeometry& faces, Scalar half_width, std::int64_t& first,
                std::int64_t& last) {
  const Scalar half = 0.5 * faces.dl;
  first = static_cast<std::int64_t>(std::floor((-half_width - half) / faces.dl - faces.offset));
  last = static_cast<std::int64_t>(std::ceil((half_width + half) / faces.dl - faces.offset));
}

/// 3D: square faces of side dl on the wall, k x k Gauss-Legendre points each (weights
/// (dl/2)^2 w_a w_b), only those in the disk of radius L = sqrt(R^2 - d^2) where the wall cuts
/// the support; each line of points (y fixed) summed plainly, the lines with compensation.
template <class K, class F, class C>
DiscreteSample boundary_3d(const K& kernel, const F& field, const FaceGeometry& faces, Scalar d) {
  const Scalar R = kernel.support_radius();
  if (d >= R) return {0.0, 0};
  const Scalar phi_i = field.value(d, 0.0, 0.0);
  const Scalar L2 = (R - d) * (R + d), d2 = d * d, R2 = R * R;
  const GaussRule rule = gauss_legendre(faces.points_per_face);
  const Scalar half = 0.5 * faces.dl;
  std::int64_t k_first = 0, k_last = -1;
  face_range(faces, std::sqrt(L2), k_first, k_last);
  CompensatedSum<Scalar> total;
  std::int64_t count = 0;
  for (std::int64_t k = k_first; k <= k_last; ++k) {
    const Scalar centre_y = (static_cast<Scalar>(k) + faces.offset) * faces.dl;
    for (std::size_t a = 0; a < rule.nodes.size(); ++a) {
      const Scalar y = centre_y + half * rule.nodes[a];
      const Scalar rest2 = L2 - y * y;
      if (!(rest2 > 0.0)) continue;
      std::int64_t m_first = 0, m_last = -1;
      face_range(faces, std::sqrt(rest2), m_first, m_last);
      Scalar line = 0;
      for (std::int64_t m = m_first; m <= m_last; ++m) {
        const Scalar centre_z = (static_cast<Scalar>(m) + faces.offset) * faces.dl;
        for (std::size_t b = 0; b < rule.nodes.size(); ++b) {
          const Scalar z = centre_z + half * rule.nodes[b];
          const Scalar r2 = d2 + y * y + z * z;
          if (r2 >= R2) continue;
          line +=
              C::apply(field.value(0.0, y, z), phi_i) * kernel.W(std::sqrt(r2)) * rule.weights[b];
          ++count;
        }
      }
      total.add(line * rule.weights[a]);
    }
  }
  return {-total.value() * half * half, count};  // n_s = -e_x
}

}  // namespace

DiscreteSample fluid_sum_ordered(const Kernel& kernel, const Field& field, Operator op,
                                 const LatticeGeometry& lattice, Scalar d) {
  return dispatch(kernel, field, op, [&](const auto& k, const auto& f, auto c) {
    using K = std::decay_t<decltype(k)>;
    using Fd = std::decay_t<decltype(f)>;
    if (k.dimension() == 3) return fluid_ordered_3d<K, Fd, decltype(c)>(k, f, lattice, d);
    return fluid_ordered<K, Fd, decltype(c)>(k, f, lattice, d);
  });
}

void fluid_sums_disordered(const Kernel& kernel, const Field& field, Operator op,
                           const LatticeGeometry& lattice, const std::vector<Scalar>& d,
                           DisorderDraw draw, int realizations, ParticleCloud& cloud,
                           std::vector<DiscreteSample>& out, std::int64_t& particles_generated) {
  dispatch(kernel, field, op, [&](const auto& k, const auto& f, auto c) {
    fluid_disordered<std::decay_t<decltype(k)>, std::decay_t<decltype(f)>, decltype(c)>(
        k, f, lattice, d, draw, realizations, cloud, out, particles_generated);
  });
}

DiscreteSample boundary_sum(const Kernel& kernel, const Field& field, Operator op,
                            const FaceGeometry& faces, Scalar d) {
  return dispatch(kernel, field, op, [&](const auto& k, const auto& f, auto c) {
    using K = std::decay_t<decltype(k)>;
    using Fd = std::decay_t<decltype(f)>;
    if (k.dimension() == 3) return boundary_3d<K, Fd, decltype(c)>(k, f, faces, d);
    return boundary<K, Fd, decltype(c)>(k, f, faces, d);
  });
}

}  // namespace sphbim::detail
