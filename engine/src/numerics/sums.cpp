#include "numerics/sums.hpp"

#include <algorithm>
#include <cmath>

#include "numerics/dispatch.hpp"
#include "numerics/quadrature.hpp"

namespace sphbim::detail {
namespace {

/// w = c(phi_j, phi_i) grad_factor(r), r^2 = r2: the pair term of every fluid sum, whatever
/// the particles' source.
template <class K, class C>
inline Scalar pair_weight(const K& kernel, Scalar phi_j, Scalar phi_i, Scalar r2) {
  return C::apply(phi_j, phi_i) * kernel.grad_factor(std::sqrt(r2));
}

template <int D>
using VecD = Eigen::Matrix<Scalar, D, 1>;

/// A run of the ordered lattice, sites (X[, Y], (first + n + o) h) for n in [0, count): summed
/// in SIMD lanes. Along the run (x - y) is constant in its leading components, so they are
/// sum(w) times that offset, and the loop accumulates only sum(w) and sum(w (x - y)_last).
template <int D, class K, class C, class F>
VecD<D> sum_lattice_run(const K& kernel, const F& field, Scalar phi_i, const Vec3& x,
                        const Lattice& lattice, const SiteRun& run) {
  const Scalar X = lattice.coordinate(0, run.i), r0 = x[0] - X;
  const Scalar Y = D == 3 ? lattice.coordinate(1, run.k) : 0.0, r1 = x[1] - Y;
  const Scalar lead2 = D == 3 ? r0 * r0 + r1 * r1 : r0 * r0;
  const Scalar x_last = x[D - 1], offset = lattice.offset[D - 1], h = lattice.h;
  const std::int64_t first = run.first, count = run.count;
  Scalar fixed = 0, last = 0;
#pragma omp simd reduction(+ : fixed, last)
  for (std::int64_t n = 0; n < count; ++n) {
    const Scalar t = (static_cast<Scalar>(first + n) + offset) * h, rl = x_last - t;
    Scalar phi_j;
    if constexpr (D == 2) {
      phi_j = field.value(X, t);
    } else {
      phi_j = field.value(X, Y, t);
    }
    const Scalar w = pair_weight<K, C>(kernel, phi_j, phi_i, lead2 + rl * rl);
    fixed += w;
    last += w * rl;
  }
  if constexpr (D == 2) {
    return VecD<2>(fixed * r0, last);
  } else {
    return VecD<3>(fixed * r0, fixed * r1, last);
  }
}

/// A stretch of a disordered cloud, particles [0, count) of the arrays: every coordinate and
/// phi loaded, summed in SIMD lanes; counts the particles with r < 1.
template <int D, class K, class C>
VecD<D> sum_cloud_stretch(const K& kernel, Scalar phi_i, const Vec3& x, const Scalar* px,
                          const Scalar* py, const Scalar* pz, const Scalar* phi, std::int64_t count,
                          std::int64_t& inside) {
  const Scalar x0 = x[0], x1 = x[1], x2 = x[2];
  Scalar s0 = 0, s1 = 0, s2 = 0;
  std::int64_t n_inside = 0;
#pragma omp simd reduction(+ : s0, s1, s2, n_inside)
  for (std::int64_t n = 0; n < count; ++n) {
    const Scalar r0 = x0 - px[n], r1 = x1 - py[n];
    Scalar r2 = r0 * r0 + r1 * r1, rz = 0;
    if constexpr (D == 3) {
      rz = x2 - pz[n];
      r2 += rz * rz;
    }
    const Scalar w = pair_weight<K, C>(kernel, phi[n], phi_i, r2);
    s0 += w * r0;
    s1 += w * r1;
    if constexpr (D == 3) s2 += w * rz;
    n_inside += r2 < 1.0 ? 1 : 0;
  }
  inside += n_inside;
  if constexpr (D == 2) {
    return VecD<2>(s0, s1);
  } else {
    return VecD<3>(s0, s1, s2);
  }
}

/// The first D components as a Vec3 (the z component 0 in 2D).
template <int D>
Vec3 as_vec3(const VecD<D>& v) {
  if constexpr (D == 2) {
    return Vec3(v.x(), v.y(), 0.0);
  } else {
    return v;
  }
}

template <int D>
Scalar value_at(const auto& field, const Vec3& x) {
  if constexpr (D == 2) {
    return field.value(x.x(), x.y());
  } else {
    return field.value(x.x(), x.y(), x.z());
  }
}

/// Runs per task of a split sum, and the fewest particles worth a split: fixed numbers, so the
/// tasks depend on the problem alone (and the result on neither).
constexpr std::size_t kRunsPerTask = 64;
constexpr std::int64_t kMinSplitParticles = 1 << 15;

template <int D, class K, class F, class C>
VectorSample ordered(const K& kernel, const F& field, const WallGeometry& geometry,
                     const Lattice& lattice, const Vec3& x, RunSplit* split) {
  const Scalar phi_i = value_at<D>(field, x);
  // Each run summed plainly (at most 2 R/dx terms, in SIMD lanes), the runs with compensation:
  // the error stays near eps however many runs (R/dx = 4096: 10^7 particles).
  CompensatedSum<VecD<D>> total;
  std::int64_t count = 0, loops = 0;
  const Ball support{x, 1.0};
  if (split == nullptr || split->team == nullptr || split->team->size() == 1) {
    geometry.visit_site_runs(lattice, {&support, 1}, [&](std::span<const SiteRun> runs) {
      for (const SiteRun& run : runs) {
        total.add(sum_lattice_run<D, K, C>(kernel, field, phi_i, x, lattice, run));
        count += run.count;
      }
      loops += static_cast<std::int64_t>(runs.size());
    });
  } else {
    // 1. The runs, in the order the geometry streams them.
    std::vector<SiteRun>& runs = split->runs;
    runs.clear();
    geometry.visit_site_runs(lattice, {&support, 1}, [&](std::span<const SiteRun> batch) {
      runs.insert(runs.end(), batch.begin(), batch.end());
    });
    for (const SiteRun& run : runs) count += run.count;
    loops = static_cast<std::int64_t>(runs.size());
    // 2. Each run's sum in its slot, by whichever member takes its task.
    std::vector<Vec3>& sums = split->run_sums;
    sums.resize(runs.size());
    auto sum_runs = [&](std::size_t task, int) {
      const std::size_t end = std::min(runs.size(), (task + 1) * kRunsPerTask);
      for (std::size_t j = task * kRunsPerTask; j < end; ++j)
        sums[j] = as_vec3<D>(sum_lattice_run<D, K, C>(kernel, field, phi_i, x, lattice, runs[j]));
    };
    const std::size_t tasks = (runs.size() + kRunsPerTask - 1) / kRunsPerTask;
    if (count < kMinSplitParticles) {
      for (std::size_t t = 0; t < tasks; ++t) sum_runs(t, 0);
    } else {
      split->team->run(tasks, sum_runs);
    }
    // 3. The slots in run order, as the streamed sum adds them (a Vec3 holds a VecD exactly).
    for (const Vec3& s : sums) total.add(s.template head<D>());
  }
  const Scalar h = lattice.h;
  return {D == 2 ? as_vec3<D>(total.value() * h * h) : as_vec3<D>(total.value() * h * h * h), count,
          loops};
}

template <int D, class K, class F, class C>
VectorSample disordered(const K& kernel, const F& field, const Lattice& lattice,
                        const ParticleCloud& cloud, std::size_t c,
                        const std::vector<Stretch>& stretches, const Vec3& x) {
  const Scalar phi_i = value_at<D>(field, x);
  CompensatedSum<VecD<D>> total;
  std::int64_t count = 0, loops = 0;
  // Blocks of a stretch summed plainly in SIMD lanes, the blocks with compensation.
  constexpr std::int64_t kBlock = 2048;
  for (const Stretch& s : stretches) {
    for (std::int64_t b = 0; b < s.count; b += kBlock, ++loops) {
      const std::size_t o = s.offset + static_cast<std::size_t>(b);
      total.add(sum_cloud_stretch<D, K, C>(kernel, phi_i, x, cloud.x.data() + o, cloud.y.data() + o,
                                           D == 3 ? cloud.z.data() + o : nullptr,
                                           cloud.phi[c].data() + o, std::min(kBlock, s.count - b),
                                           count));
    }
  }
  return {as_vec3<D>(total.value() * lattice.volume()), count, loops};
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
                       const WallGeometry& geometry, const Lattice& lattice, const Vec3& x,
                       RunSplit* split) {
  return dispatch(unit_kernel, unit_field, op, [&](const auto& k, const auto& f, auto c) {
    using K = std::decay_t<decltype(k)>;
    using F = std::decay_t<decltype(f)>;
    if (lattice.dimension == 3)
      return ordered<3, K, F, decltype(c)>(k, f, geometry, lattice, x, split);
    return ordered<2, K, F, decltype(c)>(k, f, geometry, lattice, x, split);
  });
}

VectorSample fluid_sum(const Kernel& unit_kernel, const Field& unit_field, Operator op,
                       const Lattice& lattice, const ParticleCloud& cloud, std::size_t c,
                       const std::vector<Stretch>& stretches, const Vec3& x) {
  return dispatch(unit_kernel, unit_field, op, [&](const auto& k, const auto& f, auto combine) {
    using K = std::decay_t<decltype(k)>;
    using F = std::decay_t<decltype(f)>;
    using C = decltype(combine);
    if (lattice.dimension == 3)
      return disordered<3, K, F, C>(k, f, lattice, cloud, c, stretches, x);
    return disordered<2, K, F, C>(k, f, lattice, cloud, c, stretches, x);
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
