#include "discrete_sums.hpp"

#include <algorithm>
#include <cmath>

#include "dispatch.hpp"
#include "sphbim/quadrature.hpp"

namespace sphbim::detail {
namespace {

/// Sites of rows [k_first, k_last] of one column strictly inside the support: only the two
/// end rows can sit on its edge.
std::int64_t rows_inside(const LatticeGeometry& lattice, std::int64_t k_first, std::int64_t k_last,
                         Scalar rx, Scalar R) {
  if (k_last < k_first) return 0;
  auto inside = [&](std::int64_t k) {
    const Scalar y = lattice.y(k);
    return rx * rx + y * y < R * R;
  };
  std::int64_t n = k_last - k_first + 1;
  if (!inside(k_first)) --n;
  if (k_last != k_first && !inside(k_last)) --n;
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
    count += rows_inside(lattice, k_first, k_last, rx, R);
  }
  return {total.value() * lattice.dx * lattice.dx, count};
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
    for (std::size_t j = 0; j < phi.size(); ++j) phi[j] = field.value(cloud.x[j], cloud.y[j]);
    for (std::size_t p = 0; p < d.size(); ++p) {
      const Scalar dp = d[p];
      const Scalar phi_i = field.value(dp, 0.0);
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
      const Scalar* phis = phi.data();
      // Blocks summed in SIMD lanes, the blocks with compensation (as the ordered columns).
      CompensatedSum<Scalar> total;
      std::int64_t count = 0;
      constexpr std::int64_t kBlock = 2048;
      for (std::int64_t jb = j_first; jb < j_end; jb += kBlock) {
        const std::int64_t jb_end = std::min(jb + kBlock, j_end);
        Scalar block = 0;
        std::int64_t inside = 0;
#pragma omp simd reduction(+ : block, inside)
        for (std::int64_t j = jb; j < jb_end; ++j) {
          const Scalar rx = dp - xs[j], y = ys[j];
          const Scalar r2 = rx * rx + y * y;
          block += C::apply(phis[j], phi_i) * kernel.grad_factor(std::sqrt(r2)) * rx;
          inside += r2 < R2 ? 1 : 0;
        }
        total.add(block);
        count += inside;
      }
      out[static_cast<std::size_t>(r) * d.size() + p] = {total.value() * lattice.dx * lattice.dx,
                                                         count};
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

}  // namespace

DiscreteSample fluid_sum_ordered(const Kernel& kernel, const Field& field, Operator op,
                                 const LatticeGeometry& lattice, Scalar d) {
  return dispatch(kernel, field, op, [&](const auto& k, const auto& f, auto c) {
    return fluid_ordered<std::decay_t<decltype(k)>, std::decay_t<decltype(f)>, decltype(c)>(
        k, f, lattice, d);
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
    return boundary<std::decay_t<decltype(k)>, std::decay_t<decltype(f)>, decltype(c)>(k, f, faces,
                                                                                       d);
  });
}

}  // namespace sphbim::detail
