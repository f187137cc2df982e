#pragma once
// Quadrature rules and an adaptive integrator with a checked error estimate.
//
// - Gauss-Legendre with k points on [-1, 1]: exact for polynomials of degree <= 2k - 1.
// - Gauss-Kronrod G7/K15 (QUADPACK's qk15): K15 exact to degree 22, G7 to degree 13; the
//   difference of the two is the local error estimate.
// - `integrate_adaptive` bisects the interval with the largest estimated error (QUADPACK QAG
//   strategy) until the total estimate is below tol * (integral of |f|), then reports it.

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "sphbim/types.hpp"

namespace sphbim {

struct GaussRule {
  std::vector<Scalar> nodes;    ///< on [-1, 1]
  std::vector<Scalar> weights;  ///< sum to 2
};

/// k-point Gauss-Legendre rule, nodes by Newton iteration on P_k (k >= 1).
GaussRule gauss_legendre(int k);

namespace gk15 {
/// Kronrod abscissae x_0 > x_1 > ... > x_7 = 0; odd indices are the Gauss 7-point nodes.
inline constexpr std::array<Scalar, 8> xgk = {
    0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
    0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
    0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
    0.207784955007898467600689403773245, 0.000000000000000000000000000000000};
inline constexpr std::array<Scalar, 8> wgk = {
    0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
    0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
    0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
    0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
/// Gauss 7-point weights for xgk[1], xgk[3], xgk[5], xgk[7].
inline constexpr std::array<Scalar, 4> wg = {
    0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
    0.381830050505118944950369775488975, 0.417959183673469387755102040816327};
}  // namespace gk15

template <class T>
struct QuadratureResult {
  T value{};
  Scalar error_estimate = 0;  ///< estimated absolute error (a norm for vector values)
  Scalar l1 = 0;              ///< integral of |f| (norm), the scale of the tolerance
  int intervals = 0;
  bool converged = false;
};

namespace detail {
template <class T>
Scalar magnitude(const T& v) {
  if constexpr (std::is_arithmetic_v<T>) {
    return std::abs(v);
  } else {
    return v.cwiseAbs().maxCoeff();
  }
}
template <class T>
T zero_like() {
  if constexpr (std::is_arithmetic_v<T>) {
    return T(0);
  } else {
    return T::Zero();
  }
}

template <class T>
struct GkSegment {
  Scalar a, b;
  T value;
  Scalar error, l1;
};

template <class T, class F>
GkSegment<T> gk15_segment(const F& f, Scalar a, Scalar b) {
  const Scalar c = 0.5 * (a + b), h = 0.5 * (b - a);
  const T fc = f(c);
  T kronrod = fc * gk15::wgk[7];
  T gauss = fc * gk15::wg[3];
  Scalar l1 = magnitude(fc) * gk15::wgk[7];
  for (int j = 0; j < 7; ++j) {
    const T f1 = f(c - h * gk15::xgk[j]);
    const T f2 = f(c + h * gk15::xgk[j]);
    kronrod += (f1 + f2) * gk15::wgk[j];
    l1 += (magnitude(f1) + magnitude(f2)) * gk15::wgk[j];
    if (j % 2 == 1) gauss += (f1 + f2) * gk15::wg[j / 2];
  }
  return {a, b, kronrod * h, magnitude(T((kronrod - gauss) * h)), l1 * std::abs(h)};
}
}  // namespace detail

/// Sum with Neumaier's compensation: the error stays O(eps) instead of O(n eps).
template <class T>
class CompensatedSum {
 public:
  CompensatedSum() : sum_(detail::zero_like<T>()), carry_(detail::zero_like<T>()) {}
  void add(const T& x) {
    if constexpr (std::is_arithmetic_v<T>) {
      const T t = sum_ + x;
      carry_ += std::abs(sum_) >= std::abs(x) ? (sum_ - t) + x : (x - t) + sum_;
      sum_ = t;
    } else {
      for (int i = 0; i < x.size(); ++i) {
        const Scalar t = sum_[i] + x[i];
        carry_[i] +=
            std::abs(sum_[i]) >= std::abs(x[i]) ? (sum_[i] - t) + x[i] : (x[i] - t) + sum_[i];
        sum_[i] = t;
      }
    }
  }
  T value() const { return sum_ + carry_; }

 private:
  T sum_, carry_;
};

/// Adaptive G7/K15 integration of f over the panels [breaks[0], breaks[1]], ...,
/// [breaks[n-2], breaks[n-1]] (increasing). f may return a Scalar or an Eigen vector. The
/// panel with the largest estimated error is bisected until the summed estimate is at most
/// max(rel_tol * l1, abs_tol, round-off floor); `converged` says whether it got there within
/// `max_intervals` (counted beyond the initial panels). Initial panels are how a caller
/// resolves what a 15-point rule cannot see at first: a boundary layer, an oscillation.
template <class F>
auto integrate_adaptive_panels(const F& f, const std::vector<Scalar>& breaks, Scalar rel_tol,
                               Scalar abs_tol = 0, int max_intervals = 2000) {
  using T = std::decay_t<decltype(f(breaks.front()))>;
  using Segment = detail::GkSegment<T>;
  auto worse = [](const Segment& a, const Segment& b) { return a.error < b.error; };
  std::vector<Segment> heap;  // max-heap on the error estimate
  heap.reserve(breaks.size() + static_cast<std::size_t>(max_intervals));
  for (std::size_t i = 0; i + 1 < breaks.size(); ++i) {
    if (breaks[i + 1] > breaks[i])
      heap.push_back(detail::gk15_segment<T>(f, breaks[i], breaks[i + 1]));
  }
  std::make_heap(heap.begin(), heap.end(), worse);
  const int limit = static_cast<int>(heap.size()) + max_intervals;
  QuadratureResult<T> result;
  // Totals are recomputed from scratch (compensated) at every check: a running sum would
  // drift by round-off, and the check is what decides convergence.
  auto totals = [&] {
    CompensatedSum<T> value;
    CompensatedSum<Scalar> error, l1;
    for (const Segment& s : heap) {
      value.add(s.value);
      error.add(s.error);
      l1.add(s.l1);
    }
    result = {value.value(), error.value(), l1.value(), static_cast<int>(heap.size()), false};
  };
  // Round-off floor: the estimate cannot meaningfully go below ~50 eps of the scale.
  auto target = [&] {
    return std::max({rel_tol * result.l1, abs_tol, 50.0 * 2.22e-16 * result.l1});
  };
  if (heap.empty()) {
    result.value = detail::zero_like<T>();
    result.converged = true;
    return result;
  }
  totals();
  // Between full checks the error total is updated incrementally; checks are spaced so the
  // work stays O(n log n) for n intervals.
  Scalar error = result.error_estimate;
  int next_check = static_cast<int>(heap.size());
  for (;;) {
    if (error <= target() || static_cast<int>(heap.size()) >= next_check) {
      totals();
      error = result.error_estimate;
      if (error <= target()) {
        result.converged = true;
        return result;
      }
      next_check = static_cast<int>(heap.size()) + std::max(1, static_cast<int>(heap.size()) / 8);
    }
    if (static_cast<int>(heap.size()) >= limit) break;
    std::pop_heap(heap.begin(), heap.end(), worse);
    const Segment seg = heap.back();
    const Scalar mid = 0.5 * (seg.a + seg.b);
    if (!(mid > seg.a && mid < seg.b)) {  // interval exhausted: cannot refine
      std::push_heap(heap.begin(), heap.end(), worse);
      break;
    }
    const Segment left = detail::gk15_segment<T>(f, seg.a, mid);
    const Segment right = detail::gk15_segment<T>(f, mid, seg.b);
    error += (left.error + right.error) - seg.error;
    heap.back() = left;
    std::push_heap(heap.begin(), heap.end(), worse);
    heap.push_back(right);
    std::push_heap(heap.begin(), heap.end(), worse);
  }
  totals();
  result.converged = result.error_estimate <= target();
  return result;
}

/// Adaptive G7/K15 integration of f over [a, b] (one initial panel).
template <class F>
auto integrate_adaptive(const F& f, Scalar a, Scalar b, Scalar rel_tol, Scalar abs_tol = 0,
                        int max_intervals = 2000) {
  return integrate_adaptive_panels(f, std::vector<Scalar>{a, b}, rel_tol, abs_tol,
                                   std::max(0, max_intervals - 1));
}

}  // namespace sphbim
