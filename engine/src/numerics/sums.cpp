#include "numerics/sums.hpp"

#include <algorithm>
#include <cmath>

#include "numerics/dispatch.hpp"
#include "numerics/quadrature.hpp"

namespace sphbim::detail {
namespace {

/// A run of the ordered lattice: its leading coordinates are those of the line, the last one
/// (first + n + o) h; phi is computed at each site.
template <int D, class F>
struct LatticeLine {
  static constexpr bool kLeadingFixed = true;
  const F& field;
  Scalar X = 0, Y = 0;  ///< the line's leading coordinates (Y in 3D only)
  Scalar offset = 0, h = 1;
  std::int64_t first = 0;
  Scalar last(std::int64_t n) const { return (static_cast<Scalar>(first + n) + offset) * h; }
  Scalar phi(std::int64_t, Scalar t) const {
    if constexpr (D == 2) {
      return field.value(X, t);
    } else {
      return field.value(X, Y, t);
    }
  }
};

/// A stretch of a disordered cloud: every coordinate and phi loaded.
template <int D>
struct CloudStretch {
  static constexpr bool kLeadingFixed = false;
  const Scalar *x = nullptr, *y = nullptr, *z = nullptr, *phi_ = nullptr;
  Scalar last(std::int64_t n) const { return D == 2 ? y[n] : z[n]; }
  Scalar lead(int axis, std::int64_t n) const { return axis == 0 ? x[n] : y[n]; }
  Scalar phi(std::int64_t n, Scalar) const { return phi_[n]; }
};

/// The partial sums of one line: over its particles j, w_j = c(phi_j, phi_i) grad_factor(r_j),
///   sum w_j (x - y_j)_a    for the varying axes a, and
///   sum w_j                when the leading axes are fixed: their components are that sum times
///                          (x - y)_a, constant along the line.
struct LinePartial {
  Scalar fixed = 0, lead0 = 0, lead1 = 0, last = 0;
  std::int64_t inside = 0;  ///< particles with r < 1 (counted for a cloud only)
};

/// The one loop of the fluid sum: particles n in [0, count) of `line`, in SIMD lanes.
template <int D, class K, class C, class Line>
LinePartial sum_line(const K& kernel, Scalar phi_i, const Vec3& x, const Line line,
                     Scalar lead2_fixed, std::int64_t count) {
  [[maybe_unused]] const Scalar x_last = x[D - 1], x0 = x[0], x1 = x[1];
  Scalar fixed = 0, lead0 = 0, lead1 = 0, last = 0;
  std::int64_t inside = 0;
#pragma omp simd reduction(+ : fixed, lead0, lead1, last, inside)
  for (std::int64_t n = 0; n < count; ++n) {
    const Scalar t = line.last(n), rl = x_last - t;
    Scalar lead2 = lead2_fixed, r0 = 0, r1 = 0;
    if constexpr (!Line::kLeadingFixed) {
      r0 = x0 - line.lead(0, n);
      lead2 = r0 * r0;
      if constexpr (D == 3) {
        r1 = x1 - line.lead(1, n);
        lead2 += r1 * r1;
      }
    }
    const Scalar r2 = lead2 + rl * rl;
    const Scalar w = C::apply(line.phi(n, t), phi_i) * kernel.grad_factor(std::sqrt(r2));
    last += w * rl;
    if constexpr (Line::kLeadingFixed) {
      fixed += w;
    } else {
      lead0 += w * r0;
      if constexpr (D == 3) lead1 += w * r1;
      inside += r2 < 1.0 ? 1 : 0;
    }
  }
  return {fixed, lead0, lead1, last, inside};
}

template <int D>
Scalar value_at(const auto& field, const Vec3& x) {
  if constexpr (D == 2) {
    return field.value(x.x(), x.y());
  } else {
    return field.value(x.x(), x.y(), x.z());
  }
}

template <int D, class K, class F, class C>
VectorSample ordered(const K& kernel, const F& field, const Lattice& lattice,
                     const std::vector<SiteRun>& runs, const Vec3& x) {
  const Scalar phi_i = value_at<D>(field, x);
  CompensatedSum<Vec3> total;
  std::int64_t count = 0;
  for (const SiteRun& run : runs) {
    LatticeLine<D, F> line{field, lattice.coordinate(0, run.i), 0.0, lattice.offset[D - 1],
                           lattice.h, run.first};
    const Scalar r0 = x[0] - line.X;  // (x_i - x_j) . e_x, the same along the line
    Scalar lead2 = r0 * r0, r1 = 0;
    if constexpr (D == 3) {
      line.Y = lattice.coordinate(1, run.k);
      r1 = x[1] - line.Y;
      lead2 += r1 * r1;
    }
    const LinePartial p = sum_line<D, K, C>(kernel, phi_i, x, line, lead2, run.count);
    total.add(D == 2 ? Vec3(p.fixed * r0, p.last, 0.0) : Vec3(p.fixed * r0, p.fixed * r1, p.last));
    count += run.count;
  }
  const Scalar h = lattice.h;
  return {D == 2 ? Vec3(total.value() * h * h) : Vec3(total.value() * h * h * h), count};
}

template <int D, class K, class F, class C>
VectorSample disordered(const K& kernel, const F& field, const Lattice& lattice,
                        const ParticleCloud& cloud, std::size_t c, const Vec3& x, Scalar reach) {
  const Scalar phi_i = value_at<D>(field, x);
  const Ball ball{x, reach};
  CompensatedSum<Vec3> total;
  std::int64_t count = 0;
  const CloudStretch<D> all{cloud.x.data(), cloud.y.data(), D == 3 ? cloud.z.data() : nullptr,
                            cloud.phi[c].data()};
  for (std::size_t r = 0; r < cloud.runs.size(); ++r) {
    // The stretch of this run whose sites lie within reach of x: the particles farther away
    // come from sites beyond R + 8 sigma, and cannot reach the support.
    const SiteRun& run = cloud.runs[r];
    const Scalar u = lattice.coordinate(0, run.i) - x.x();
    Scalar across2 = u * u, half2 = (reach - u) * (reach + u);
    if constexpr (D == 3) {
      const Scalar v = lattice.coordinate(1, run.k) - x.y();
      across2 += v * v;
      half2 -= v * v;
    }
    if (!(half2 > 0.0)) continue;
    std::int64_t first = 0, last = -1;
    if (!indices_in_ball(lattice, ball, across2, half2, first, last)) continue;
    first = std::max(first, run.first);
    last = std::min(last, run.first + run.count - 1);
    if (first > last) continue;
    const std::size_t offset = cloud.start[r] + static_cast<std::size_t>(first - run.first);
    CloudStretch<D> stretch = all;
    stretch.x += offset;
    stretch.y += offset;
    if constexpr (D == 3) stretch.z += offset;
    stretch.phi_ += offset;
    const LinePartial p = sum_line<D, K, C>(kernel, phi_i, x, stretch, 0.0, last - first + 1);
    total.add(D == 2 ? Vec3(p.lead0, p.last, 0.0) : Vec3(p.lead0, p.lead1, p.last));
    count += p.inside;
  }
  return {total.value() * lattice.volume(), count};
}

template <int D, class K, class F, class C>
VectorSample faces(const K& kernel, const F& field, const WallGeometry& geometry,
                   const FaceLayout& layout, const Vec3& x) {
  const Scalar phi_i = value_at<D>(field, x);
  CompensatedSum<Vec3> total;
  std::int64_t count = 0;
  geometry.face_points(layout, x, [&](std::span<const FacePoint> points) {
    for (const FacePoint& p : points) {
      const Scalar r = std::sqrt((p.position - x).squaredNorm());
      const Scalar w = C::apply(value_at<D>(field, p.position), phi_i) * kernel.W(r) * p.weight;
      total.add(w * p.normal_out);
    }
    count += static_cast<std::int64_t>(points.size());
  });
  return {total.value(), count};
}

}  // namespace

VectorSample fluid_sum(const Kernel& unit_kernel, const Field& unit_field, Operator op,
                       const Lattice& lattice, const std::vector<SiteRun>& runs, const Vec3& x) {
  return dispatch(unit_kernel, unit_field, op, [&](const auto& k, const auto& f, auto c) {
    using K = std::decay_t<decltype(k)>;
    using F = std::decay_t<decltype(f)>;
    if (lattice.dimension == 3) return ordered<3, K, F, decltype(c)>(k, f, lattice, runs, x);
    return ordered<2, K, F, decltype(c)>(k, f, lattice, runs, x);
  });
}

VectorSample fluid_sum(const Kernel& unit_kernel, const Field& unit_field, Operator op,
                       const Lattice& lattice, const ParticleCloud& cloud, std::size_t c,
                       const Vec3& x, Scalar reach) {
  return dispatch(unit_kernel, unit_field, op, [&](const auto& k, const auto& f, auto combine) {
    using K = std::decay_t<decltype(k)>;
    using F = std::decay_t<decltype(f)>;
    using C = decltype(combine);
    if (lattice.dimension == 3) return disordered<3, K, F, C>(k, f, lattice, cloud, c, x, reach);
    return disordered<2, K, F, C>(k, f, lattice, cloud, c, x, reach);
  });
}

VectorSample boundary_sum(const Kernel& unit_kernel, const Field& unit_field, Operator op,
                          const WallGeometry& geometry, const FaceLayout& faces_layout,
                          const Vec3& x) {
  return dispatch(unit_kernel, unit_field, op, [&](const auto& k, const auto& f, auto c) {
    using K = std::decay_t<decltype(k)>;
    using F = std::decay_t<decltype(f)>;
    if (k.dimension() == 3) return faces<3, K, F, decltype(c)>(k, f, geometry, faces_layout, x);
    return faces<2, K, F, decltype(c)>(k, f, geometry, faces_layout, x);
  });
}

}  // namespace sphbim::detail
