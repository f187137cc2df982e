// The boundary reference of a closed triangle mesh against exact facts, for each Wendland
// kernel: the 3D plane's own reference (detail::references on the plane's section) at the middle
// of a big box's face, with the error estimate bounding the actual error; an independent nested
// Cartesian quadrature over the faces' rectangles near an edge and a corner; for a constant
// field, minus mesh_wall_factor's grad gamma on an icosphere and a rotated box; translation
// invariance, the box's axis permutations, the flip of the fluid's side; continuity 1e-14 from a
// face, an edge and a vertex; and bad input.
#include "numerics/mesh_boundary_reference.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "geometry/mesh_generators.hpp"
#include "geometry/mesh_wall_factor.hpp"
#include "numerics/quadrature.hpp"

namespace sphbim::test {
namespace {

using detail::mesh_boundary_reference;
using detail::ReferenceValue;
using detail::TriangleMesh;

/// Tolerances relative to the bound of the integral of |c W| (max |c| times int W dS), all the
/// references' accuracy: the plane's reference and the invariances; the independent Cartesian
/// quadrature (measured within 2e-16); continuity (x moved 1e-14 changes B by O(1e-14)).
constexpr Scalar kPlane = 1e-12;
constexpr Scalar kInvariance = 1e-12;
constexpr Scalar kBruteForce = 1e-12;
constexpr Scalar kContinuity = 1e-12;

const std::array<KernelType, 3> kKernels = {KernelType::wendland_c2, KernelType::wendland_c4,
                                            KernelType::wendland_c6};

Kernel unit_kernel(KernelType type) {
  return make_kernel(type, 1.0, 3);
}

ReferenceValue reference(const Kernel& k, const Field& f, Operator op, const TriangleMesh& m,
                         bool inside, const Vec3& x) {
  return mesh_boundary_reference(k, f, op, m.vertices, m.triangles, inside, x);
}

/// The fields of the tests: the affine default, a quadratic and a sine with every component.
std::vector<Field> fields() {
  QuadraticField q;
  q.c = 0.2;
  q.g = Vec3Param(0.5, -1.0, 0.3);
  q.H << 1.0, 0.4, -0.3, 0.4, -2.0, 0.7, -0.3, 0.7, 0.5;
  SineField s;
  s.A = 1.5;
  s.k = Vec3Param(1.3, 0.7, -2.1);
  s.p = 0.3;
  ExponentialField e;
  e.A = 0.7;
  e.k = Vec3Param(-1.2, 0.4, 0.9);
  return {AffineField{}, q, s, e};
}

/// A bound of |phi| within 2 of the origin (the supports of the tests' probes; translated
/// fields are shifted with the probe): 2 |phi| bounds |c| for every operator.
Scalar field_bound(const Field& f) {
  return std::visit(
      [](const auto& g) -> Scalar {
        using F = std::decay_t<decltype(g)>;
        if constexpr (std::is_same_v<F, AffineField>) {
          return std::abs(g.c) + 2.0 * g.g.norm();
        } else if constexpr (std::is_same_v<F, QuadraticField>) {
          return std::abs(g.c) + 2.0 * g.g.norm() + 2.0 * g.H.norm();
        } else if constexpr (std::is_same_v<F, SineField>) {
          return std::abs(g.A);
        } else {
          return std::abs(g.A) * std::exp(2.0 * g.k.norm());
        }
      },
      f);
}

Scalar W_of(const Kernel& k, Scalar r) {
  return std::visit([&](const auto& kk) { return kk.W(r); }, k);
}

/// int W dS over the disc of a plane at distance d: 2 pi int_d^1 W(r) r dr.
Scalar disc_kernel_integral(const Kernel& k, Scalar d) {
  return 2.0 * kPi *
         integrate_adaptive([&](Scalar r) { return W_of(k, r) * r; }, d, 1.0, 1e-14).value;
}

/// The scale the tolerances are relative to: a bound of int |c W| dS over `walls` planes.
Scalar scale_bound(const Kernel& k, const Field& f, int walls = 3) {
  return 2.0 * field_bound(f) * walls * disc_kernel_integral(k, 0.0);
}

/// The engine's 3D plane boundary reference at depth d (wall X = 0, fluid X > 0).
ReferenceValue plane_reference(const Kernel& k, const Field& f, Operator op, Scalar d) {
  detail::Section section;
  section.x = Vec2(d, 0.0);
  section.on_wall = !(d > 0.0);
  section.axial = true;
  const Scalar L = std::sqrt((1.0 - d) * (1.0 + d));
  section.pieces.push_back({Vec2(0.0, 0.0), Vec2::UnitY(), Vec2::UnitX(), -L, L});
  detail::ReferenceRequest request;
  request.boundary = true;
  return *detail::references(section, k, f, op, Vec3(d, 0.0, 0.0), request, 1.0).boundary;
}

Scalar max_difference(const Vec3& a, const Vec3& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

// --- the plane --------------------------------------------------------------------------------

TEST(MeshBoundaryReference, MatchesThePlaneAtAFaceOfABigBox) {
  // The face X = 0 of [0, 20] x [-10, 10]^2: the support reaches no other face, and the face's
  // diagonal passes through the foot of the probe.
  const TriangleMesh box = detail::mesh_box(Vec3(0, -10, -10), Vec3(20, 10, 10));
  for (const KernelType type : kKernels) {
    const Kernel k = unit_kernel(type);
    for (const Field& f : fields()) {
      for (const Operator op : {Operator::difference, Operator::plain, Operator::symmetric}) {
        for (const Scalar d : {0.0, 1e-14, 0.1, 0.5, 0.9, 0.999}) {
          SCOPED_TRACE(testing::Message() << to_string(type) << " " << field_type_name(f) << " "
                                          << to_string(op) << " d = " << d);
          const ReferenceValue mesh = reference(k, f, op, box, true, Vec3(d, 0, 0));
          const ReferenceValue plane = plane_reference(k, f, op, d);
          const Scalar scale = 2.0 * field_bound(f) * disc_kernel_integral(k, d);
          const Scalar error = max_difference(mesh.value, plane.value);
          EXPECT_LE(error, kPlane * scale)
              << mesh.value.transpose() << " vs " << plane.value.transpose();
          // The estimates bound the actual error, and meet the tolerance themselves.
          EXPECT_LE(error, mesh.error_estimate + plane.error_estimate);
          EXPECT_LE(mesh.error_estimate, kPlane * scale);
        }
      }
    }
  }
}

// --- an independent integral near an edge and a corner ----------------------------------------

/// B for the box [0, 20]^3 near its corner at the origin, as the nested Cartesian integrals
/// over the three faces through it (the others are beyond the support), each over its
/// rectangle clipped to the support disc, with breaks where an inner limit switches from the
/// circle to the rectangle's side and where the integrand peaks (the lines through the foot).
Vec3 brute_force_corner(const Kernel& k, const Field& field, Operator op, const Vec3& x) {
  const Scalar phi_i =
      std::visit([&](const auto& f) { return f.value(x.x(), x.y(), x.z()); }, field);
  auto c = [&](Scalar phi) {
    return op == Operator::difference ? phi - phi_i : op == Operator::symmetric ? phi + phi_i : phi;
  };
  Vec3 out = Vec3::Zero();
  for (int a = 0; a < 3; ++a) {
    const int iu = (a + 1) % 3, iv = (a + 2) % 3;
    const Scalar h = x[a];
    if (!(h < 1.0)) continue;
    const Scalar rho_c = std::sqrt((1.0 - h) * (1.0 + h));
    const Scalar xu = x[iu], xv = x[iv];
    const Scalar u_lo = std::max(0.0, xu - rho_c), u_hi = xu + rho_c;
    if (!(u_hi > u_lo)) continue;
    std::vector<Scalar> breaks = {u_lo};
    for (const Scalar b : {xu, xu - std::sqrt(std::max(0.0, rho_c * rho_c - xv * xv)),
                           xu + std::sqrt(std::max(0.0, rho_c * rho_c - xv * xv))})
      if (b > u_lo && b < u_hi) breaks.push_back(b);
    breaks.push_back(u_hi);
    std::sort(breaks.begin(), breaks.end());
    auto inner = [&](Scalar u) {
      const Scalar du = u - xu;
      const Scalar l = std::sqrt(std::max(0.0, (rho_c - du) * (rho_c + du)));
      const Scalar v_lo = std::max(0.0, xv - l), v_hi = xv + l;
      if (!(v_hi > v_lo)) return 0.0;
      std::vector<Scalar> vb = {v_lo};
      if (xv > v_lo && xv < v_hi) vb.push_back(xv);
      vb.push_back(v_hi);
      return integrate_adaptive_panels(
                 [&](Scalar v) {
                   Vec3 y = Vec3::Zero();
                   y[iu] = u;
                   y[iv] = v;
                   const Scalar phi = std::visit(
                       [&](const auto& f) { return f.value(y.x(), y.y(), y.z()); }, field);
                   return c(phi) * W_of(k, (y - x).norm());
                 },
                 vb, 1e-14, 0.0, 4000)
          .value;
    };
    const Scalar face = integrate_adaptive_panels(inner, breaks, 1e-13, 0.0, 4000).value;
    out[a] -= face;  // n_out = -e_a
  }
  return out;
}

TEST(MeshBoundaryReference, MatchesACartesianIntegralNearAnEdgeAndACorner) {
  const TriangleMesh box = detail::mesh_box(Vec3(0, 0, 0), Vec3(20, 20, 20));
  const std::vector<Vec3> probes = {Vec3(0.3, 0.25, 5.0), Vec3(0.0, 0.0, 5.0), Vec3(0.3, 0.2, 0.4),
                                    Vec3(0.05, 0.6, 0.02), Vec3(0.0, 0.0, 0.0)};
  for (const KernelType type : kKernels) {
    const Kernel k = unit_kernel(type);
    for (const Field& f : fields()) {
      for (const Vec3& x : probes) {
        SCOPED_TRACE(testing::Message()
                     << to_string(type) << " " << field_type_name(f) << " x = " << x.transpose());
        const Vec3 expected = brute_force_corner(k, f, Operator::difference, x);
        const ReferenceValue got = reference(k, f, Operator::difference, box, true, x);
        EXPECT_LE(max_difference(got.value, expected), kBruteForce * scale_bound(k, f))
            << got.value.transpose() << " vs " << expected.transpose();
      }
    }
  }
}

// --- a constant field: minus grad gamma ------------------------------------------------------

TEST(MeshBoundaryReference, OfAConstantIsMinusGradGammaOnAnySurface) {
  // With c = 1, B = sum_T n_out int_T W dS = -grad gamma, which mesh_wall_factor integrates by
  // another route (edge integrals of closed radial antiderivatives). The icosphere's and the
  // rotated box's triangles meet the support at every angle, their feet mostly outside them.
  Mat3Param rotation;
  rotation = Eigen::AngleAxis<Scalar>(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  TriangleMesh rotated = detail::mesh_box(Vec3(0, 0, 0), Vec3(3, 2, 2.5));
  for (Vec3& v : rotated.vertices) v = rotation * v;
  const std::vector<std::pair<TriangleMesh, std::vector<Vec3>>> cases = {
      {detail::mesh_sphere(1.5, 2),
       {Vec3(0.2, -0.3, 0.4), Vec3(0.9, 0.8, 0.1), Vec3(1.2, 0.6, -0.5), Vec3(0, 0, 1.5)}},
      {rotated,
       {rotation * Vec3(0.3, 0.2, 0.4), rotation * Vec3(0.0, 0.0, 0.7),
        rotation * Vec3(2.9, 1.5, 0.2), rotation * Vec3(1.5, 1.0, 1.2)}}};
  AffineField one;
  one.c = 1.0;
  one.g.setZero();
  for (const KernelType type : kKernels) {
    const Kernel k = unit_kernel(type);
    for (const auto& [mesh, probes] : cases) {
      for (const Vec3& x : probes) {
        for (const bool inside : {true, false}) {
          SCOPED_TRACE(testing::Message() << to_string(type) << " x = " << x.transpose());
          const ReferenceValue b = reference(k, one, Operator::plain, mesh, inside, x);
          const detail::MeshWallFactor w =
              detail::mesh_wall_factor(k, mesh.vertices, mesh.triangles, inside, x);
          EXPECT_LE(max_difference(b.value, -w.grad_gamma), kPlane * scale_bound(k, one))
              << b.value.transpose() << " vs " << -w.grad_gamma.transpose();
          EXPECT_LE(max_difference(b.value, -w.grad_gamma),
                    b.error_estimate + w.grad_error_estimate);
        }
      }
    }
  }
}

// --- invariances ------------------------------------------------------------------------------

/// The field phi(y - shift): the same values about the shifted probe.
Field shifted(const Field& field, const Vec3& shift) {
  return std::visit(
      [&](auto f) -> Field {
        using F = std::decay_t<decltype(f)>;
        if constexpr (std::is_same_v<F, AffineField>) {
          f.c -= f.g.dot(shift);
        } else if constexpr (std::is_same_v<F, QuadraticField>) {
          f.c += -f.g.dot(shift) + 0.5 * shift.dot(f.H * shift);
          f.g -= f.H * shift;
        } else if constexpr (std::is_same_v<F, SineField>) {
          f.p -= f.k.dot(shift);
        } else {
          f.A *= std::exp(-f.k.dot(shift));
        }
        return f;
      },
      field);
}

TEST(MeshBoundaryReference, IsInvariantUnderTranslation) {
  const Vec3 shift(123.4, -56.7, 89.1);
  const TriangleMesh box = detail::mesh_box(Vec3(0, 0, 0), Vec3(20, 20, 20));
  TriangleMesh moved = box;
  for (Vec3& v : moved.vertices) v += shift;
  const Vec3 x(0.3, 0.2, 0.4);
  for (const KernelType type : kKernels) {
    const Kernel k = unit_kernel(type);
    for (const Field& f : fields()) {
      SCOPED_TRACE(testing::Message() << to_string(type) << " " << field_type_name(f));
      const Vec3 here = reference(k, f, Operator::difference, box, true, x).value;
      const Vec3 there =
          reference(k, shifted(f, shift), Operator::difference, moved, true, x + shift).value;
      EXPECT_LE(max_difference(here, there), kInvariance * scale_bound(k, f));
    }
  }
}

/// The field phi(P^T y) of phi under the axis permutation P.
Field permuted(const Field& field, const Mat3Param& P) {
  return std::visit(
      [&](auto f) -> Field {
        using F = std::decay_t<decltype(f)>;
        if constexpr (std::is_same_v<F, AffineField>) {
          f.g = P * f.g;
        } else if constexpr (std::is_same_v<F, QuadraticField>) {
          f.g = P * f.g;
          f.H = P * f.H * P.transpose();
        } else {
          f.k = P * f.k;
        }
        return f;
      },
      field);
}

TEST(MeshBoundaryReference, PermutingTheBoxAxesPermutesTheComponents) {
  // The box [0, 20]^3 is its own image; its triangulation is not, which the integral ignores.
  const TriangleMesh box = detail::mesh_box(Vec3(0, 0, 0), Vec3(20, 20, 20));
  Mat3Param cyclic, swap;
  cyclic << 0, 1, 0, 0, 0, 1, 1, 0, 0;
  swap << 0, 1, 0, 1, 0, 0, 0, 0, 1;
  const Vec3 x(0.3, 0.2, 0.4);
  for (const KernelType type : kKernels) {
    const Kernel k = unit_kernel(type);
    for (const Field& f : fields()) {
      const Vec3 b = reference(k, f, Operator::difference, box, true, x).value;
      for (const Mat3Param& P : {cyclic, swap}) {
        SCOPED_TRACE(testing::Message() << to_string(type) << " " << field_type_name(f));
        const Vec3 image =
            reference(k, permuted(f, P), Operator::difference, box, true, P * x).value;
        EXPECT_LE(max_difference(image, P * b), kInvariance * scale_bound(k, f));
      }
    }
  }
}

TEST(MeshBoundaryReference, FluidOutsideFlipsTheNormal) {
  const TriangleMesh box = detail::mesh_box(Vec3(0, 0, 0), Vec3(20, 20, 20));
  const Kernel k = unit_kernel(KernelType::wendland_c2);
  for (const Field& f : fields()) {
    for (const Vec3& x : {Vec3(-0.3, 0.2, 0.4), Vec3(0.0, 0.0, 0.0), Vec3(0.2, -0.1, -0.5)}) {
      const Vec3 inside = reference(k, f, Operator::difference, box, true, x).value;
      const Vec3 outside = reference(k, f, Operator::difference, box, false, x).value;
      EXPECT_LE(max_difference(outside, -inside), kInvariance * scale_bound(k, f));
      EXPECT_GT(inside.norm(), 1e-3);
    }
  }
}

// --- continuity -------------------------------------------------------------------------------

TEST(MeshBoundaryReference, IsContinuousAtAFaceAnEdgeAndAVertex) {
  const TriangleMesh box = detail::mesh_box(Vec3(0, 0, 0), Vec3(20, 20, 20));
  const Scalar e = 1e-14;
  const std::vector<std::pair<Vec3, Vec3>> pairs = {{Vec3(0, 5, 6), Vec3(e, 5, 6)},
                                                    {Vec3(0, 0, 5), Vec3(e, e, 5)},
                                                    {Vec3(0, 0, 0), Vec3(e, e, e)},
                                                    {Vec3(0, 0, 0), Vec3(e, 2 * e, 0.5 * e)}};
  for (const KernelType type : kKernels) {
    const Kernel k = unit_kernel(type);
    for (const Field& f : fields()) {
      for (const auto& [on, near] : pairs) {
        SCOPED_TRACE(testing::Message() << to_string(type) << " " << field_type_name(f)
                                        << " x = " << near.transpose());
        const Vec3 a = reference(k, f, Operator::difference, box, true, on).value;
        const Vec3 b = reference(k, f, Operator::difference, box, true, near).value;
        EXPECT_LE(max_difference(a, b), kContinuity * scale_bound(k, f));
      }
    }
  }
}

// --- bad input --------------------------------------------------------------------------------

TEST(MeshBoundaryReference, RefusesBadInput) {
  TriangleMesh box = detail::mesh_box(Vec3(0, 0, 0), Vec3(2, 2, 2));
  const Field f = AffineField{};
  const Vec3 x(0.5, 0.5, 0.5);
  EXPECT_THROW(reference(make_kernel(KernelType::wendland_c2, 2.0, 3), f, Operator::difference, box,
                         true, x),
               std::invalid_argument);
  EXPECT_THROW(reference(make_kernel(KernelType::wendland_c4, 1.0, 2), f, Operator::difference, box,
                         true, x),
               std::invalid_argument);
  box.triangles[3][1] = static_cast<int>(box.vertices.size());
  EXPECT_THROW(
      reference(unit_kernel(KernelType::wendland_c2), f, Operator::difference, box, true, x),
      std::invalid_argument);
  box.triangles[3][1] = -1;
  EXPECT_THROW(
      reference(unit_kernel(KernelType::wendland_c2), f, Operator::difference, box, true, x),
      std::invalid_argument);
}

}  // namespace
}  // namespace sphbim::test
