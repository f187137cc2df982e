#pragma once
// One scalar alias and the Eigen aliases, for the whole engine.

#include <Eigen/Core>
#include <stdexcept>
#include <string>

namespace sphbim {

using Scalar = double;
using Vec2 = Eigen::Matrix<Scalar, 2, 1>;
using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
using Mat2 = Eigen::Matrix<Scalar, 2, 2>;

inline constexpr Scalar kPi = 3.141592653589793238462643383279502884;

/// A scene the engine refuses to evaluate. `key` is the dotted path of the offending
/// scene entry (e.g. "particles.R_over_dx") so the edge can report it as the user wrote it.
class InvalidScene : public std::invalid_argument {
 public:
  InvalidScene(std::string key, const std::string& message)
      : std::invalid_argument(key + ": " + message), key_(std::move(key)) {}
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

/// A numerical procedure that could not reach its promised accuracy (e.g. an adaptive
/// quadrature whose error estimate stayed above tolerance). Never silently ignored.
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace sphbim
