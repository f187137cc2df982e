#pragma once
// What the planar and the general evaluators share: the keys of their term caches, the timing
// of the discrete sums, and relative errors without NaN.

#include <array>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <vector>
#include <cmath>
#include <algorithm>
#include <stdexcept>

#include "scene_geometry.hpp"
#include "sphbim/evaluator.hpp"
#include "sphbim/field.hpp"
#include "sphbim/quadrature.hpp"
#include "sphbim/result.hpp"

namespace sphbim::detail {

/// Key of exactly the scene values a term depends on: their bit patterns, hashed and compared
/// as words (no allocation; a sweep looks keys up millions of times).
class TermKey {
 public:
  TermKey& add(Scalar v) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof v);
    return add(bits);
  }
  TermKey& add(std::uint64_t v) {
    if (size_ == words_.size()) throw std::logic_error("TermKey: too many words");
    words_[size_++] = v;
    return *this;
  }
  TermKey& add(int v) { return add(static_cast<std::uint64_t>(static_cast<std::int64_t>(v))); }
  template <class M>
  TermKey& add_all(const M& m) {
    for (Eigen::Index i = 0; i < m.size(); ++i) add(m.data()[i]);
    return *this;
  }
  /// The field's type and parameters.
  TermKey& add_field(const Field& field) {
    add(static_cast<int>(field.index()));
    std::visit(
        [&](const auto& f) {
          using F = std::decay_t<decltype(f)>;
          if constexpr (std::is_same_v<F, AffineField>) add(f.c).add_all(f.g);
          if constexpr (std::is_same_v<F, QuadraticField>) add(f.c).add_all(f.g).add_all(f.H);
          if constexpr (std::is_same_v<F, SineField>) add(f.A).add_all(f.k).add(f.p);
          if constexpr (std::is_same_v<F, ExponentialField>) add(f.A).add_all(f.k);
        },
        field);
    return *this;
  }
  bool operator==(const TermKey& o) const {
    return size_ == o.size_ && std::equal(words_.begin(), words_.begin() + size_, o.words_.begin());
  }
  std::size_t hash() const {
    std::uint64_t h = 0x9e3779b97f4a7c15ULL ^ size_;
    for (std::size_t i = 0; i < size_; ++i) {
      h ^= words_[i] + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
      h *= 0xff51afd7ed558ccdULL;
    }
    return static_cast<std::size_t>(h ^ (h >> 33));
  }

 private:
  std::array<std::uint64_t, 48> words_{};  // the largest key (two quadratic fields) has 41
  std::size_t size_ = 0;
};

struct TermKeyHash {
  std::size_t operator()(const TermKey& k) const { return k.hash(); }
};

/// The fluid term also depends on the particles, nothing else.
inline TermKey fluid_key(TermKey key, const Scene& s) {
  key.add(s.particles.R_over_dx).add_all(s.particles.offset).add(sigma_absolute(s));
  if (is_disordered(s)) {
    key.add(static_cast<std::uint64_t>(s.particles.disorder.seed))
        .add(s.particles.disorder.realizations);
  }
  return key;
}

/// The boundary term also depends on the faces, nothing else.
inline TermKey boundary_key(TermKey key, const Scene& s) {
  key.add(s.faces.R_over_dl).add(s.faces.offset).add(s.faces.points_per_face);
  return key;
}

using Clock = std::chrono::steady_clock;
inline Scalar seconds_since(Clock::time_point start) {
  return std::chrono::duration<Scalar>(Clock::now() - start).count();
}

struct Timed {
  Scalar seconds = 0;  ///< minimum over the repetitions
  int repetitions = 0;
};

/// Runs `work` once for its result and again as TimingOptions asks, for the time alone.
template <class Work>
Timed time_repeated(const TimingOptions& options, Work&& work) {
  Timed t{std::numeric_limits<Scalar>::infinity(), 0};
  Scalar total = 0;
  do {
    const auto start = Clock::now();
    work();
    const Scalar s = seconds_since(start);
    t.seconds = std::min(t.seconds, s);
    total += s;
    ++t.repetitions;
  } while ((t.repetitions < options.min_repetitions || total < options.min_seconds) &&
           t.repetitions < options.max_repetitions);
  return t;
}

/// |exact - discrete| / |exact|; undefined (no value, never NaN) when the reference is zero,
/// as at d = R where the boundary term vanishes and E_dl has no finite limit.
inline std::optional<Scalar> relative_error(Scalar exact, Scalar discrete) {
  if (exact == 0.0) return std::nullopt;
  return std::abs((exact - discrete) / exact);
}

inline ErrorValue single(std::optional<Scalar> v) {
  return ErrorValue{v, std::nullopt};
}

/// Statistics of an error over the realizations (a single value for one).
inline ErrorValue statistics(const std::vector<std::optional<Scalar>>& samples) {
  if (samples.size() == 1) return single(samples.front());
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
