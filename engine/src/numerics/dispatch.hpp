#pragma once
// The closed sets (kernel x field x operator) are resolved once per sum, here; the sums are
// templates over the concrete types, so their loops contain no virtual call or variant visit.

#include <variant>

#include "sphbim/field.hpp"
#include "sphbim/kernel.hpp"
#include "sphbim/scene.hpp"

namespace sphbim::detail {

/// phi_j and phi_i combined as each operator weighs a neighbour.
/// `uses_phi_i`: whether the combination carries the round-off of phi_i (eps |phi_i| per term),
/// a floor that no refinement of a quadrature removes.
struct PlainCombine {
  static constexpr bool uses_phi_i = false;
  static Scalar apply(Scalar phi_j, Scalar) { return phi_j; }
};
struct DifferenceCombine {
  static constexpr bool uses_phi_i = true;
  static Scalar apply(Scalar phi_j, Scalar phi_i) { return phi_j - phi_i; }
};
struct SymmetricCombine {
  static constexpr bool uses_phi_i = true;
  static Scalar apply(Scalar phi_j, Scalar phi_i) { return phi_j + phi_i; }
};

template <class Fn>
decltype(auto) dispatch(const Kernel& kernel, const Field& field, Operator op, Fn&& fn) {
  return std::visit(
      [&](const auto& k, const auto& f) -> decltype(auto) {
        switch (op) {
          case Operator::difference:
            return fn(k, f, DifferenceCombine{});
          case Operator::symmetric:
            return fn(k, f, SymmetricCombine{});
          case Operator::plain:
            break;
        }
        return fn(k, f, PlainCombine{});
      },
      kernel, field);
}

}  // namespace sphbim::detail
