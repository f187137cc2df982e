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
  std::array<std::uint64_t, 56> words_{};  // the largest key (two quadratic fields) has 45
  std::size_t size_ = 0;
};

struct TermKeyHash {
  std::size_t operator()(const TermKey& k) const { return k.hash(); }
};

}  // namespace sphbim::detail
