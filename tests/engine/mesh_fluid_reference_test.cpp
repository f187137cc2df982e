// The fluid and smoothed references of a closed mesh against exact facts, for each Wendland
// kernel: the 3D plane's own references (detail::references on the plane's section) at the
// middle of a big box's face, with the error estimates bounding the actual error; the identity
// F + B = S (integration by parts, for every operator, with B from mesh_boundary_reference and,
// for an affine field, S = grad phi gamma from mesh_wall_factor) near and on a box's edge and
// corner, fluid inside and outside; both again for layers up to |k| = 200 (mirrored behind the
// wall, where the cones would otherwise see e^200); inside + outside = the whole ball; translation
// invariance; continuity 1e-14 from a face, an edge and a vertex; and bad input. (The cost per
// probe is measured apart: 66-74 ms near a box corner with the affine field, 184-420 ms with a
// sine.)
#include "numerics/mesh_fluid_reference.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <stdexcept>
#include <variant>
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

// --- a thin layer: the cones' pieces behind the wall see the layer mirrored -----------------

ExponentialField layer(const Vec3& k) {
  ExponentialField e;
  e.A = 1.0;
  e.k = Vec3Param(k);
  return e;
}

TEST(MeshFluidReference, MatchesThePlaneForAThinLayerAtAFace) {
  // exp(-K x) decays into the fluid of the big box's face X = 0; behind the wall, where the
  // cones reach, it would grow by up to e^K. Outside the box, exp(K x) decays into the fluid
  // at X < 0, the plane's mirror image.
  const TriangleMesh box = detail::mesh_box(Vec3(0, -10, -10), Vec3(20, 10, 10));
  const Kernel k = unit_kernel(KernelType::wendland_c4);
  struct Case {
    Scalar K, relative;
  };
  for (const Case c : {Case{100.0, 1e-12}, Case{200.0, 1e-11}}) {
    for (const Scalar d : {0.0, 0.02, 0.3}) {
      for (const bool inside : {true, false}) {
        SCOPED_TRACE(testing::Message() << "K " << c.K << " d " << d << " inside " << inside);
        const Scalar side = inside ? 1.0 : -1.0;
        const Vec3 x(side * d, 0, 0);
        const ExponentialField e = layer(Vec3(-side * c.K, 0, 0));
        const Scalar gamma =
            detail::mesh_wall_factor(k, box.vertices, box.triangles, inside, x).gamma;
        const auto plane =
            plane_references(k, layer(Vec3(-c.K, 0, 0)), Operator::difference, d, gamma);
        const Vec3 mirror(side, 1.0, 1.0);
        const ReferenceValue F = fluid(k, e, Operator::difference, box, inside, x);
        const Vec3 plane_F = mirror.cwiseProduct(plane.fluid->value);
        EXPECT_LE(max_difference(F.value, plane_F), c.relative * plane_F.norm())
            << F.value.transpose() << " vs " << plane_F.transpose();
        EXPECT_LE(max_difference(F.value, plane_F), F.error_estimate + plane.fluid->error_estimate);
        const ReferenceValue S = smoothed(k, e, box, inside, x);
        const Vec3 plane_S = mirror.cwiseProduct(plane.smoothed->value);
        EXPECT_LE(max_difference(S.value, plane_S), c.relative * plane_S.norm())
            << S.value.transpose() << " vs " << plane_S.transpose();
        EXPECT_LE(max_difference(S.value, plane_S),
                  S.error_estimate + plane.smoothed->error_estimate);
      }
    }
  }
}

TEST(MeshFluidReference, FluidPlusBoundaryIsSmoothedForAThinLayerAtAnEdgeAndACorner) {
  // exp(k . y), |k| = 200, growing out of the fluid toward the edge x = y = 0 and toward the
  // corner of [0, 20]^3: on the edge, near the corner and on it (where the mirror's plane passes
  // through the probe and every piece has a kink along it).
  const TriangleMesh box = detail::mesh_box(Vec3(0, 0, 0), Vec3(20, 20, 20));
  const Kernel k = unit_kernel(KernelType::wendland_c4);
  struct Case {
    Vec3 x, direction;
  };
  for (const Case& c : {Case{Vec3(0, 0, 5), Vec3(-1.0, -0.6, 0.0)},
                        Case{Vec3(0.05, 0.6, 0.02), Vec3(-1.0, -0.6, -0.3)},
                        Case{Vec3(0, 0, 0), Vec3(-1.0, -0.6, -0.3)}}) {
    SCOPED_TRACE(testing::Message() << "x " << c.x.transpose());
    const ExponentialField e = layer(200.0 * c.direction.normalized());
    const ReferenceValue F = fluid(k, e, Operator::difference, box, true, c.x);
    const ReferenceValue B = detail::mesh_boundary_reference(
        k, e, Operator::difference, box.vertices, box.triangles, true, c.x);
    const ReferenceValue S = smoothed(k, e, box, true, c.x);
    const Scalar error = max_difference(F.value + B.value, S.value);
    // The estimates grow with |k|^2 (the exponent's rounding times the layer's largest value):
    // 2.5e-8 to 8.6e-8 of |S| measured, against estimates of 7e-7 to 9e-5.
    EXPECT_LE(error, 2e-7 * S.value.norm()) << S.value.transpose();
    EXPECT_LE(error, F.error_estimate + B.error_estimate + S.error_estimate);
  }
}

// --- the identity F + B = S near and on an edge and a corner ----------------------------------

Scalar W_of(const Kernel& k, Scalar r) {
  return std::visit([&](const auto& kk) { return kk.W(r); }, k);
}

/// A bound of B: |c| times int W dS over three discs through the probe.
Scalar boundary_scale(const Kernel& k, const Field& f) {
  const Scalar disc =
      2.0 * kPi *
      integrate_adaptive([&](Scalar r) { return W_of(k, r) * r; }, 0.0, 1.0, 1e-14).value;
  return 2.0 * value_bound(f) * 3.0 * disc;
}

Scalar identity_scale(const Kernel& k, const Field& f) {
  return fluid_scale(k, f) + boundary_scale(k, f) + smoothed_scale(k, f);
}

/// Probes near and on the edge x = y = 0 and the corner of [0, 20]^3, in it and out of it.
const std::vector<Vec3>& corner_probes() {
  static const std::vector<Vec3> probes = {
      Vec3(0.3, 0.25, 5.0),  Vec3(0.0, 0.0, 5.0),    Vec3(-0.2, 0.4, 5.0),  Vec3(0.3, 0.2, 0.4),
      Vec3(0.05, 0.6, 0.02), Vec3(0.0, 0.0, 0.0),    Vec3(0.0, 0.3, 0.2),   Vec3(0.0, 0.0, 0.45),
      Vec3(-0.3, 0.2, 0.4),  Vec3(-0.2, -0.3, -0.1), Vec3(-0.5, -0.5, -0.5)};
  return probes;
}

TEST(MeshFluidReference, FluidPlusBoundaryIsSmoothedNearAnEdgeAndACorner) {
  // Integrating c grad_x W = -c grad_y W by parts over the fluid in the support (W vanishes on
  // the support's sphere): F = -B + int W grad_y c, and grad_y c = grad phi for every operator.
  // Every operator on one kernel and field, then each other kernel and field with one operator:
  // the cones and their pieces are the same for every combination (a sine's F costs 4x an
  // affine one's, so the full product would take minutes).
  struct Case {
    KernelType kernel;
    bool sine;
    std::vector<Operator> operators;
  };
  const std::vector<Case> cases = {
      {KernelType::wendland_c2, false, {kOperators.begin(), kOperators.end()}},
      {KernelType::wendland_c4, true, {Operator::difference}},
      {KernelType::wendland_c6, false, {Operator::symmetric}}};
  const TriangleMesh box = detail::mesh_box(Vec3(0, 0, 0), Vec3(20, 20, 20));
  for (const Case& c : cases) {
    const Kernel k = unit_kernel(c.kernel);
    const Field f = c.sine ? Field(sine()) : Field(affine());
    for (const bool inside : {true, false}) {
      for (const Vec3& x : corner_probes()) {
        const ReferenceValue s = smoothed(k, f, box, inside, x);
        const Scalar scale = identity_scale(k, f);
        if (const auto* a = std::get_if<AffineField>(&f)) {
          // For an affine field S = grad phi gamma.
          const detail::MeshWallFactor w =
              detail::mesh_wall_factor(k, box.vertices, box.triangles, inside, x);
          const Vec3 g = a->g;
          EXPECT_LE(max_difference(s.value, g * w.gamma), kIdentity * scale)
              << to_string(c.kernel) << " inside " << inside << " x " << x.transpose();
        }
        for (const Operator op : c.operators) {
          SCOPED_TRACE(testing::Message()
                       << to_string(c.kernel) << " " << field_type_name(f) << " " << to_string(op)
                       << " inside " << inside << " x " << x.transpose());
          const ReferenceValue F = fluid(k, f, op, box, inside, x);
          const ReferenceValue B =
              detail::mesh_boundary_reference(k, f, op, box.vertices, box.triangles, inside, x);
          const Scalar error = max_difference(F.value + B.value, s.value);
          EXPECT_LE(error, kIdentity * scale);
          EXPECT_LE(error, F.error_estimate + B.error_estimate + s.error_estimate);
        }
      }
    }
  }
}

TEST(MeshFluidReference, FluidPlusBoundaryIsSmoothedNearAnIcosphere) {
  // Triangles off the axes, several in the support: F + B = grad phi gamma for an affine field.
  const TriangleMesh sphere = detail::mesh_sphere(3.0, 2);
  const Kernel k = unit_kernel(KernelType::wendland_c4);
  const AffineField a = affine();
  for (const bool inside : {true, false}) {
    for (const Vec3& x : {Vec3(0.3, -0.5, 2.6), Vec3(1.9, 1.1, -2.2), Vec3(-0.4, 0.2, 3.2)}) {
      const detail::MeshWallFactor w =
          detail::mesh_wall_factor(k, sphere.vertices, sphere.triangles, inside, x);
      for (const Operator op : kOperators) {
        SCOPED_TRACE(testing::Message()
                     << to_string(op) << " inside " << inside << " x " << x.transpose());
        const ReferenceValue F = fluid(k, a, op, sphere, inside, x);
        const ReferenceValue B =
            detail::mesh_boundary_reference(k, a, op, sphere.vertices, sphere.triangles, inside, x);
        EXPECT_LE(max_difference(F.value + B.value, Vec3(a.g) * w.gamma),
                  kIdentity * identity_scale(k, a));
      }
    }
  }
}

// --- inside and outside, translation, continuity ----------------------------------------------

TEST(MeshFluidReference, InsideAndOutsideMakeTheWholeBall) {
  // The whole ball as the fluid inside a box whose walls are beyond the support.
  const TriangleMesh box = detail::mesh_box(Vec3(0, 0, 0), Vec3(20, 20, 20));
  const TriangleMesh big = detail::mesh_box(Vec3(-10, -10, -10), Vec3(30, 30, 30));
  const Kernel k = unit_kernel(KernelType::wendland_c4);
  const std::vector<Vec3>& all = corner_probes();
  // Near an edge, near the corner, on it, and two probes outside the box.
  const std::vector<Vec3> probes = {all[0], all[3], all[5], all[8], all[10]};
  for (const Field& f : {Field(affine()), Field(sine())}) {
    const std::vector<Operator> operators =
        std::holds_alternative<AffineField>(f)
            ? std::vector<Operator>(kOperators.begin(), kOperators.end())
            : std::vector<Operator>{Operator::difference};
    for (const Vec3& x : probes) {
      SCOPED_TRACE(testing::Message() << field_type_name(f) << " x " << x.transpose());
      for (const Operator op : operators) {
        const Vec3 in = fluid(k, f, op, box, true, x).value;
        const Vec3 out = fluid(k, f, op, box, false, x).value;
        const Vec3 full = fluid(k, f, op, big, true, x).value;
        EXPECT_LE(max_difference(in + out, full), kIdentity * fluid_scale(k, f)) << to_string(op);
      }
      const Vec3 in = smoothed(k, f, box, true, x).value;
      const Vec3 out = smoothed(k, f, box, false, x).value;
      const Vec3 full = smoothed(k, f, big, true, x).value;
      EXPECT_LE(max_difference(in + out, full), kIdentity * smoothed_scale(k, f));
    }
  }
}

TEST(MeshFluidReference, IsInvariantUnderTranslation) {
  const Vec3 t(3.7, -2.1, 5.3);
  const TriangleMesh box = detail::mesh_box(Vec3(0, 0, 0), Vec3(20, 20, 20));
  const TriangleMesh moved = detail::mesh_box(t, t + Vec3(20, 20, 20));
  // phi'(y) = phi(y - t).
  AffineField a = affine(), a_moved = a;
  a_moved.c = a.c - Vec3(a.g).dot(t);
  SineField s = sine(), s_moved = s;
  s_moved.p = s.p - Vec3(s.k).dot(t);
  const Kernel k = unit_kernel(KernelType::wendland_c2);
  for (const auto& [f, f_moved] : {std::pair<Field, Field>{a, a_moved}, {s, s_moved}}) {
    for (const bool inside : {true, false}) {
      for (const Vec3& x : {Vec3(0.3, 0.2, 0.4), Vec3(0.0, 0.0, 0.0), Vec3(-0.2, 0.4, 5.0)}) {
        SCOPED_TRACE(testing::Message()
                     << field_type_name(f) << " inside " << inside << " x " << x.transpose());
        for (const Operator op : kOperators) {
          EXPECT_LE(max_difference(fluid(k, f, op, box, inside, x).value,
                                   fluid(k, f_moved, op, moved, inside, x + t).value),
                    kInvariance * fluid_scale(k, f))
              << to_string(op);
        }
        EXPECT_LE(max_difference(smoothed(k, f, box, inside, x).value,
                                 smoothed(k, f_moved, moved, inside, x + t).value),
                  kInvariance * smoothed_scale(k, f));
      }
    }
  }
}

TEST(MeshFluidReference, IsContinuousAtAFaceAnEdgeAndAVertex) {
  // On the wall the references are the limits from inside; F and S are continuous
  // in x on both sides of the wall, so the probe 1e-14 off it, in and out, agrees with it.
  const TriangleMesh box = detail::mesh_box(Vec3(0, 0, 0), Vec3(20, 20, 20));
  const Kernel k = unit_kernel(KernelType::wendland_c6);
  const Field f = affine();
  const Scalar eps = 1e-14;
  for (const Vec3& on :
       {Vec3(0.0, 0.3, 0.45), Vec3(0.0, 0.0, 0.45), Vec3(0.0, 0.0, 0.0), Vec3(0.0, 5.0, 5.0)}) {
    for (const bool inside : {true, false}) {
      const Vec3 s_on = smoothed(k, f, box, inside, on).value;
      for (const Operator op : {Operator::difference, Operator::plain}) {
        const Vec3 f_on = fluid(k, f, op, box, inside, on).value;
        for (const Vec3& off :
             {Vec3(eps, eps, eps), Vec3(-eps, -eps, -eps), Vec3(-eps, 0.0, 0.0)}) {
          SCOPED_TRACE(testing::Message() << "on " << on.transpose() << " off " << off.transpose()
                                          << " inside " << inside << " " << to_string(op));
          EXPECT_LE(max_difference(f_on, fluid(k, f, op, box, inside, on + off).value),
                    kContinuity * fluid_scale(k, f));
          if (op == Operator::difference) {
            EXPECT_LE(max_difference(s_on, smoothed(k, f, box, inside, on + off).value),
                      kContinuity * smoothed_scale(k, f));
          }
        }
      }
    }
  }
}

TEST(MeshFluidReference, RejectsBadInput) {
  const TriangleMesh box = detail::mesh_box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  EXPECT_THROW(detail::mesh_fluid_reference(make_kernel(KernelType::wendland_c2, 2.0, 3), affine(),
                                            Operator::plain, box.vertices, box.triangles, true,
                                            Vec3(0.5, 0.5, 0.5)),
               std::invalid_argument);
  std::vector<std::array<int, 3>> bad = box.triangles;
  bad[3][1] = 8;
  EXPECT_THROW(detail::mesh_smoothed_reference(unit_kernel(KernelType::wendland_c2), affine(),
                                               box.vertices, bad, true, Vec3(0.5, 0.5, 0.5)),
               std::invalid_argument);
}

}  // namespace
}  // namespace sphbim::test
