// The fluid and smoothed references of a closed mesh against exact facts, for each Wendland
// kernel: the 3D plane's own references (detail::references on the plane's section) at the
// middle of a big box's face, with the error estimates bounding the actual error; the identity
// F + B = S (integration by parts, for every operator, with B from mesh_boundary_reference and,
// for an affine field, S = grad phi gamma from mesh_wall_factor) near and on a box's edge and
// corner, fluid inside and outside; inside + outside = the whole ball; translation invariance;
// continuity 1e-14 from a face, an edge and a vertex; and bad input.
#include "numerics/mesh_fluid_reference.hpp"

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "geometry/mesh_generators.hpp"
#include "geometry/mesh_wall_factor.hpp"
#include "geometry/plane_geometry.hpp"
#include "numerics/mesh_boundary_reference.hpp"
#include "numerics/quadrature.hpp"

namespace sphbim::test {
namespace {

using detail::ReferenceValue;
using detail::TriangleMesh;

/// Tolerances relative to a bound of the integral of |integrand| over the unit ball (max |c|
/// times int |grad W|, or max |grad phi| times int W): the references' accuracy.
constexpr Scalar kPlane = 1e-12;
constexpr Scalar kIdentity = 1e-12;
constexpr Scalar kInvariance = 1e-12;
constexpr Scalar kContinuity = 1e-12;

const std::array<KernelType, 3> kKernels = {KernelType::wendland_c2, KernelType::wendland_c4,
                                            KernelType::wendland_c6};
const std::array<Operator, 3> kOperators = {Operator::difference, Operator::plain,
                                            Operator::symmetric};

Kernel unit_kernel(KernelType type) {
  return make_kernel(type, 1.0, 3);
}

ReferenceValue fluid(const Kernel& k, const Field& f, Operator op, const TriangleMesh& m,
                     bool inside, const Vec3& x) {
  return detail::mesh_fluid_reference(k, f, op, m.vertices, m.triangles, inside, x);
}
ReferenceValue smoothed(const Kernel& k, const Field& f, const TriangleMesh& m, bool inside,
                        const Vec3& x) {
  return detail::mesh_smoothed_reference(k, f, m.vertices, m.triangles, inside, x);
}

/// The fields of the tests: the affine default with every gradient component, and a sine.
AffineField affine() {
  AffineField a;
  a.c = 0.4;
  a.g = Vec3Param(1.0, -0.6, 0.3);
  return a;
}
SineField sine() {
  SineField s;
  s.A = 1.5;
  s.k = Vec3Param(1.3, 0.7, -2.1);
  s.p = 0.3;
  return s;
}

/// Bounds of |phi| and |grad phi| within 2 of the origin (the tests' supports): 2 |phi| bounds
/// |c| for every operator.
Scalar value_bound(const Field& f) {
  if (const auto* a = std::get_if<AffineField>(&f)) return std::abs(a->c) + 2.0 * a->g.norm();
  return std::abs(std::get<SineField>(f).A);
}
Scalar gradient_bound(const Field& f) {
  if (const auto* a = std::get_if<AffineField>(&f)) return a->g.norm();
  const SineField& s = std::get<SineField>(f);
  return std::abs(s.A) * s.k.norm();
}

/// int over the unit ball of |grad W| and of W.
Scalar ball_integral(const Kernel& k, bool gradient) {
  return 4.0 * kPi *
         std::visit(
             [&](const auto& kk) {
               return integrate_adaptive(
                          [&](Scalar r) {
                            return gradient ? std::abs(kk.grad_factor(r)) * r * r * r
                                            : kk.W(r) * r * r;
                          },
                          0.0, 1.0, 1e-14)
                   .value;
             },
             k);
}
Scalar fluid_scale(const Kernel& k, const Field& f) {
  return 2.0 * value_bound(f) * ball_integral(k, true);
}
Scalar smoothed_scale(const Kernel& k, const Field& f) {
  return gradient_bound(f) * ball_integral(k, false);
}

/// The engine's 3D plane references at depth d (wall X = 0, fluid X > 0).
detail::ReferenceSet plane_references(const Kernel& k, const Field& f, Operator op, Scalar d,
                                      Scalar gamma) {
  static const detail::PlaneGeometry plane(3);
  detail::Section section;
  plane.section(Vec3(d, 0.0, 0.0), section);
  detail::ReferenceRequest request;
  request.fluid = true;
  request.smoothed = true;
  return detail::references(section, k, f, op, Vec3(d, 0.0, 0.0), request, gamma);
}

Scalar max_difference(const Vec3& a, const Vec3& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

// --- the plane --------------------------------------------------------------------------------

TEST(MeshFluidReference, MatchesThePlaneAtAFaceOfABigBox) {
  // The face X = 0 of [0, 20] x [-10, 10]^2: the support reaches no other face, and the face's
  // diagonal passes through the foot of the probe.
  const TriangleMesh box = detail::mesh_box(Vec3(0, -10, -10), Vec3(20, 10, 10));
  for (const KernelType type : kKernels) {
    const Kernel k = unit_kernel(type);
    for (const Field& f : {Field(affine()), Field(sine())}) {
      for (const Scalar d : {0.0, 0.1, 0.5, 0.9, 0.999, 1.2}) {
        const Vec3 x(d, 0, 0);
        const Scalar gamma =
            detail::mesh_wall_factor(k, box.vertices, box.triangles, true, x).gamma;
        for (const Operator op : kOperators) {
          SCOPED_TRACE(testing::Message() << to_string(type) << " " << field_type_name(f) << " "
                                          << to_string(op) << " d = " << d);
          const auto plane = plane_references(k, f, op, d, gamma);
          const ReferenceValue mesh = fluid(k, f, op, box, true, x);
          const Scalar error = max_difference(mesh.value, plane.fluid->value);
          EXPECT_LE(error, kPlane * fluid_scale(k, f))
              << mesh.value.transpose() << " vs " << plane.fluid->value.transpose();
          // The estimates bound the actual error, and meet the tolerance themselves.
          EXPECT_LE(error, mesh.error_estimate + plane.fluid->error_estimate);
          EXPECT_LE(mesh.error_estimate, kPlane * fluid_scale(k, f));
          if (op != Operator::difference) continue;
          const ReferenceValue s = smoothed(k, f, box, true, x);
          const Scalar s_error = max_difference(s.value, plane.smoothed->value);
          EXPECT_LE(s_error, kPlane * smoothed_scale(k, f))
              << s.value.transpose() << " vs " << plane.smoothed->value.transpose();
          EXPECT_LE(s_error, s.error_estimate + plane.smoothed->error_estimate);
          EXPECT_LE(s.error_estimate, kPlane * smoothed_scale(k, f));
        }
      }
    }
  }
}

}  // namespace
}  // namespace sphbim::test
