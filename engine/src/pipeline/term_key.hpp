#pragma once
// The keys of the evaluator's term caches: exactly the scene values a term depends on, as bit
// patterns, hashed and compared as words (no allocation; a sweep looks keys up millions of
// times).

#include <array>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <variant>

#include "sphbim/field.hpp"

namespace sphbim::detail {

/// Up to `Capacity` words. The hash runs four independent lanes: a probe's key is some thirty
/// words, and one multiply chain over them would be most of a cached point's cost.
template <std::size_t Capacity>
class TermKey {
 public:
  void clear() { size_ = 0; }
  TermKey& add(Scalar v) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof v);
    return add(bits);
  }
  TermKey& add(std::uint64_t v) {
    if (size_ == Capacity) throw std::logic_error("TermKey: too many words");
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
    constexpr std::uint64_t kOdd = 0x9e3779b97f4a7c15ULL;
    std::array<std::uint64_t, 4> lane{size_, 0x243f6a8885a308d3ULL, 0x13198a2e03707344ULL,
                                      0xa4093822299f31d0ULL};
    for (std::size_t i = 0; i < size_; ++i) lane[i % 4] = (lane[i % 4] ^ words_[i]) * kOdd;
    std::uint64_t h = lane[0] ^ rotate(lane[1], 17) ^ rotate(lane[2], 31) ^ rotate(lane[3], 47);
    h = (h ^ (h >> 33)) * 0xff51afd7ed558ccdULL;  // a final mix: every word reaches every bit
    return static_cast<std::size_t>(h ^ (h >> 33));
  }

 private:
  static std::uint64_t rotate(std::uint64_t x, int r) { return (x << r) | (x >> (64 - r)); }
  std::array<std::uint64_t, Capacity> words_{};
  std::size_t size_ = 0;
};

struct TermKeyHash {
  template <std::size_t Capacity>
  std::size_t operator()(const TermKey<Capacity>& k) const {
    return k.hash();
  }
};

/// Kernel, operator, fields and the probe: the largest (the divergence of two quadratic fields)
/// has 35 words.
using ProbeKey = TermKey<40>;
/// What a discrete term adds to its probe's key: the particles (7 words) or the faces (3).
using SumKey = TermKey<8>;

}  // namespace sphbim::detail
