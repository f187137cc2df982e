#include "pipeline/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "numerics/quadrature.hpp"

namespace sphbim::detail {

std::optional<Scalar> relative_error(Scalar exact, Scalar exact_error, Scalar discrete) {
  if (!(std::abs(exact) > exact_error)) return std::nullopt;
  return std::abs((exact - discrete) / exact);
}

ErrorValue statistics(const std::vector<std::optional<Scalar>>& samples) {
  if (samples.size() == 1) return ErrorValue{samples.front(), std::nullopt};
  ErrorStats st;
  CompensatedSum<Scalar> sum, sum_sq;
  st.min = std::numeric_limits<Scalar>::infinity();
  st.max = -st.min;
  for (const auto& s : samples) {
    if (!s) {
      ++st.undefined;
      continue;
    }
    sum.add(*s);
    sum_sq.add(*s * *s);
    st.min = std::min(st.min, *s);
    st.max = std::max(st.max, *s);
    ++st.count;
  }
  if (st.count == 0) return ErrorValue{std::nullopt, std::nullopt};
  const Scalar n = st.count;
  st.mean = sum.value() / n;
  st.rms = std::sqrt(sum_sq.value() / n);
  // Second pass for the variance: the one-pass formula cancels when std << mean.
  CompensatedSum<Scalar> dev;
  for (const auto& s : samples)
    if (s) dev.add((*s - st.mean) * (*s - st.mean));
  st.std = st.count > 1 ? std::sqrt(dev.value() / (n - 1.0)) : 0.0;
  st.standard_error = st.std / std::sqrt(n);
  return ErrorValue{std::nullopt, st};
}

}  // namespace sphbim::detail
