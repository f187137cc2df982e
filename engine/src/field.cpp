#include "sphbim/field.hpp"

namespace sphbim {

const char* field_type_name(const Field& field) {
  struct Name {
    const char* operator()(const AffineField&) const { return "affine"; }
    const char* operator()(const QuadraticField&) const { return "quadratic"; }
    const char* operator()(const SineField&) const { return "sine"; }
    const char* operator()(const ExponentialField&) const { return "exponential"; }
  };
  return std::visit(Name{}, field);
}

}  // namespace sphbim
