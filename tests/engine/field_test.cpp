// Fields: values by their formulas, analytic gradients against central differences, names.
#include "sphbim/field.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "independent.hpp"
#include "tolerance.hpp"

namespace sphbim::test {
namespace {

Field quadratic_field() {
  QuadraticField q;
  q.c = 0.3;
  q.g = Vec3Param(1.0, -2.0, 0.5);
  q.H << 2.0, 0.7, -0.4,  //
      0.7, -1.0, 0.2,     //
      -0.4, 0.2, 3.0;
  return q;
}

std::vector<Field> sample_fields() {
  return {AffineField{}, AffineField{-2.5, Vec3Param(0.3, -1.7, 0.9)}, quadratic_field(),
          SineField{1.5, Vec3Param(2.0, -1.0, 0.5), 0.3},
          ExponentialField{0.7, Vec3Param(-3.0, 0.5, 1.0)}};
}

TEST(Fields, DefaultIsThePapersField) {
  const Field f = std::get<Gradient>(Scene{}.quantity).field;
  ASSERT_TRUE(std::holds_alternative<AffineField>(f));
  EXPECT_WITHIN(field_value(f, Vec2(0.0, 0.0)), 1.0, tol::kRoundOff);
  EXPECT_WITHIN(field_value(f, Vec2(0.37, -5.0)), 1.37, tol::kRoundOff);
  const Vec2 g = field_gradient(f, Vec2(0.2, 0.1));
  EXPECT_WITHIN(g[0], 1.0, tol::kRoundOff);
  EXPECT_WITHIN(g[1], 0.0, tol::kRoundOff);
}

TEST(Fields, ValuesFollowTheirFormulas) {
  const Vec2 x(0.4, -0.3);
  const Vec3 y(0.4, -0.3, 0.8);
  EXPECT_WITHIN(field_value(AffineField{-2.5, Vec3Param(0.3, -1.7, 0.9)}, x),
                -2.5 + 0.3 * 0.4 + 1.7 * 0.3, tol::kRoundOff);
  EXPECT_WITHIN(field_value(AffineField{-2.5, Vec3Param(0.3, -1.7, 0.9)}, y),
                -2.5 + 0.3 * 0.4 + 1.7 * 0.3 + 0.9 * 0.8, tol::kRoundOff);
  const double quad = 0.3 + (0.4 + 0.6) + 0.5 * (2.0 * 0.16 + 2 * 0.7 * 0.4 * -0.3 - 1.0 * 0.09);
  EXPECT_WITHIN(field_value(quadratic_field(), x), quad, tol::kRoundOff);
  EXPECT_WITHIN(field_value(SineField{1.5, Vec3Param(2.0, -1.0, 0.5), 0.3}, x),
                1.5 * std::sin(0.8 + 0.3 + 0.3), tol::kRoundOff);
  EXPECT_WITHIN(field_value(ExponentialField{0.7, Vec3Param(-3.0, 0.5, 1.0)}, x),
                0.7 * std::exp(-1.2 - 0.15), tol::kRoundOff);
}

template <int D>
void check_gradient(const Field& field, const Eigen::Matrix<double, D, 1>& x) {
  using V = Eigen::Matrix<double, D, 1>;
  const V g = field_gradient(field, x);
  const double h = 1e-5;
  for (int i = 0; i < D; ++i) {
    V e = V::Zero();
    e[i] = h;
    const double fd = (field_value(field, V(x + e)) - field_value(field, V(x - e))) / (2 * h);
    EXPECT_WITHIN(g[i], fd, tol::kFiniteDifference)
        << field_type_name(field) << ", component " << i << ", dimension " << D;
  }
}

TEST(Fields, GradientsMatchCentralDifferences) {
  for (const Field& f : sample_fields()) {
    check_gradient<2>(f, Vec2(0.31, -0.47));
    check_gradient<2>(f, Vec2(1.2, 0.9));
    check_gradient<3>(f, Vec3(0.31, -0.47, 0.2));
  }
}

TEST(Fields, OnlyTheAffineFieldIsAffine) {
  EXPECT_TRUE(AffineField::is_affine);
  EXPECT_FALSE(QuadraticField::is_affine);
  EXPECT_FALSE(SineField::is_affine);
  EXPECT_FALSE(ExponentialField::is_affine);
}

TEST(Fields, TypeNamesAreDistinct) {
  std::set<std::string> names;
  for (const Field& f : sample_fields()) names.insert(field_type_name(f));
  EXPECT_EQ(names.size(), 4u);
  for (const auto& n : names) EXPECT_FALSE(n.empty());
}

}  // namespace
}  // namespace sphbim::test
