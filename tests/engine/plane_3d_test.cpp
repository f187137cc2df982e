// The 3D planar wall: a cubic lattice of spacing dx in the half ball of the support, square
// faces of side dl on the wall, the 3D gamma and the 3D continuous references. Checked against
// quadratures and sums written here (independent.hpp's rule and kernels, full 3D tensor rules:
// no axial reduction), for the identities of affine and constant fields, and for the orders of
// E_dx and E_dl at the wall; the 3D Table I is solved and checked for stability.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "independent.hpp"
#include "numerics/disorder.hpp"
#include "sphbim/sphbim.hpp"
#include "sphbim/verification/orders.hpp"
#include "sphbim/verification/results.hpp"
#include "sphbim/verification/scenes.hpp"
#include "tolerance.hpp"

namespace sphbim::test {
namespace {

using verification::to_string;

using verification::error_value;

constexpr double kPiTest = 3.141592653589793238462643383279502884;

/// Point probe p of a scene.
Vec3 off_probe_position(const Scene& s, std::size_t p) {
  return std::get<PointProbes>(s.probes).points.at(p);
}

/// The default scene in 3D at the given ratios.
Scene scene_3d(double R_over_dx = 4, double R_over_dl = 4) {
  Scene s = verification::default_scene(3);
  s.particles.R_over_dx = R_over_dx;
  s.faces.R_over_dl = R_over_dl;
  return s;
}

// --- gamma ------------------------------------------------------------------------------------

/// 1 - gamma in 3D as the kernel's integral over the slabs beyond the wall: int_delta^1 A(t) dt,
/// A(t) = 2 pi alpha int_0^sqrt(1 - t^2) w(sqrt(t^2 + rho^2)) rho drho, nested Gauss-Legendre on
/// w itself (wall_test.cpp's reference integrates tail moments in the gap instead).
double slab_tail_3d(const RefKernel& k, double delta) {
  const auto plane = [&](double t) {
    const double L = std::sqrt((1 - t) * (1 + t));
    const auto ring = [&](double rho) {
      return 2 * kPiTest * k.alpha() * k.w_gap(1 - std::sqrt(t * t + rho * rho)) * rho;
    };
    return ref_integrate(ring, 0.0, L, 40);
  };
  return ref_integrate(plane, delta, 1.0, 40);
}

TEST(Plane3dGamma, MatchesASlabQuadratureForEveryKernel) {
  for (const KernelType type :
       {KernelType::wendland_c2, KernelType::wendland_c4, KernelType::wendland_c6}) {
    const Kernel kernel = make_kernel(type, 1.0, 3);
    const RefKernel ref{type, 1.0, 3};
    for (const double delta : {0.0, 0.1, 0.3, 0.5, 0.7, 0.8, 0.95}) {
      const WallFactor f = plane_wall_factor(kernel, delta);
      const double tail = slab_tail_3d(ref, delta);
      EXPECT_WITHIN(f.gamma, 1 - tail, tol::kGamma) << to_string(type) << ", delta " << delta;
      EXPECT_WITHIN(f.one_minus_gamma, tail, (Tolerance{1e-15, 1e-10}))
          << to_string(type) << ", delta " << delta;
    }
  }
}

TEST(Plane3dGamma, EvaluationReportsThePolynomial) {
  Scene s = scene_3d();
  s.probes = NormalProbes{{0.0, 0.125, 0.25, 0.5, 0.75}};
  s.outputs = OutputSet{false, false, true, false, false};
  const double table[] = {0.5, 0.6809345781803, 0.8275833129883, 0.974609375, 0.999397277832};
  const auto result = evaluate(s);
  for (std::size_t p = 0; p < result.probes.size(); ++p)
    EXPECT_WITHIN(result.probes[p].gamma, table[p], tol::kTable) << "probe " << p;
}

// --- continuous references ------------------------------------------------------------------

struct FieldCase {
  std::string name;
  Field field;
};

std::vector<FieldCase> general_fields() {
  QuadraticField q;
  q.c = 0.5;
  q.g = Vec3Param(1.0, -0.7, 0.4);
  q.H << 1.0, 0.3, -0.2, 0.3, 2.0, 0.5, -0.2, 0.5, -1.0;
  return {{"quadratic", q},
          {"sine_transverse", SineField{1.0, Vec3Param(1.5, 2.0, -1.0), 0.3}},
          {"exponential_transverse", ExponentialField{1.0, Vec3Param(-2.0, 1.0, 0.5)}}};
}

/// F and B at the wall (d = 0) by full tensor rules in 3D, without the axial reduction:
/// r and u = cos(theta) by Gauss-Legendre, the angle about the normal by the trapezoid rule
/// (spectral for periodic integrands).
struct BruteForce {
  double fluid = 0, boundary = 0;
};
BruteForce brute_force_at_wall(const Field& field, Operator op) {
  const RefKernel k{KernelType::wendland_c2, 1.0, 3};
  const double phi_i = field_value(field, Vec3(0.0, 0.0, 0.0));
  const double sign = operator_sign(op);  // c = phi_j + sign phi_i
  const int n_psi = 96;
  const RefRule& rr = ref_rule(40);
  long double F = 0, B = 0;
  for (std::size_t a = 0; a < rr.x.size(); ++a) {
    const double r = 0.5 * (1 + rr.x[a]), wr = 0.5 * rr.w[a];
    for (std::size_t b = 0; b < rr.x.size(); ++b) {
      const double u = 0.5 * (1 + rr.x[b]), wu = 0.5 * rr.w[b];
      const double s = r * std::sqrt((1 - u) * (1 + u));
      for (int m = 0; m < n_psi; ++m) {
        const double psi = 2 * kPiTest * m / n_psi;
        const Vec3 x(r * u, s * std::cos(psi), s * std::sin(psi));
        const double c = field_value(field, x) + sign * phi_i;
        // grad_x W(x - x') . e_x = G(r) (x - x') . e_x = -G(r) r u; dV = r^2 dr du dpsi
        F += wr * wu * (2 * kPiTest / n_psi) * c * (-k.G(r) * r * u) * r * r;
      }
    }
    for (int m = 0; m < n_psi; ++m) {
      const double psi = 2 * kPiTest * m / n_psi;
      const Vec3 x(0.0, r * std::cos(psi), r * std::sin(psi));
      const double c = field_value(field, x) + sign * phi_i;
      B -= wr * (2 * kPiTest / n_psi) * c * k.W(r) * r;  // n_out = -e_x
    }
  }
  return {static_cast<double>(F), static_cast<double>(B)};
}

TEST(Plane3dReferences, MatchATensorQuadratureAtTheWall) {
  for (const FieldCase& c : general_fields()) {
    for (const Operator op : {Operator::plain, Operator::difference}) {
      Scene s = scene_3d();
      s.quantity = Gradient{c.field};
      s.op = op;
      s.outputs = OutputSet{true, false, false, false, false};
      const ProbeResult p = evaluate(s).probes.at(0);
      const BruteForce ref = brute_force_at_wall(c.field, op);
      // The engine's terms are divided by gamma(0) = 1/2.
      EXPECT_WITHIN(p.fluid.exact.value() * 0.5, ref.fluid, tol::kReference)
          << c.name << " " << to_string(op);
      EXPECT_WITHIN(p.boundary.exact.value() * 0.5, ref.boundary, tol::kReference)
          << c.name << " " << to_string(op);
    }
  }
}

TEST(Plane3dReferences, FluidPlusBoundaryIsTheGradientForAffineFields) {
  // F + B = grad phi . e_x to 1e-12, every kernel, operator and probe; g has components along
  // the wall too (they must cancel).
  for (const KernelType type :
       {KernelType::wendland_c2, KernelType::wendland_c4, KernelType::wendland_c6}) {
    for (const Operator op : {Operator::plain, Operator::difference, Operator::symmetric}) {
      Scene s = scene_3d();
      s.kernel.type = type;
      s.op = op;
      s.quantity = Gradient{AffineField{1.3, Vec3Param(0.8, -0.6, 0.45)}};
      s.probes = NormalProbes{{0.0, 0.3, 0.7, 0.99, 1.0}};
      s.outputs = OutputSet{true, false, false, false, true};
      for (const ProbeResult& p : evaluate(s).probes) {
        EXPECT_WITHIN(p.fluid.exact.value() + p.boundary.exact.value(), 0.8, tol::kReference)
            << to_string(type) << " " << to_string(op) << ", d/R " << p.d_over_R;
        // An affine field is smoothed exactly: no round-off in its E_smooth.
        EXPECT_EQ(error_value(p.E_smooth), 0.0);
      }
    }
  }
}

// A probe anywhere: at (d, y0, z0), with y0 and z0 whole numbers of spacings and of faces, the
// lattice and the faces about it are those about the normal probe at d; the field moved by
// (0, y0, z0) (moved here by hand, each family's own way) must then give every term the same, to
// round-off, for every family and operator and along any direction.
TEST(Plane3dReferences, AProbeOffTheAxisIsTheNormalProbeOfTheMovedField) {
  const Vec3 t(0.0, 0.5, -1.0);  // 2 and -4 spacings at R/dx = 4, 1 and -2 faces at R/dl = 2
  const QuadraticField quadratic{0.3, Vec3Param(0.5, -1, 2),
                                 (Mat3Param() << 1, 2, 0, 2, 1, 0.5, 0, 0.5, 3).finished()};
  const std::pair<Field, Field> fields[] = {
      {AffineField{1.3, Vec3Param(0.8, -0.6, 0.45)},
       AffineField{1.3 + Vec3Param(0.8, -0.6, 0.45).dot(t), Vec3Param(0.8, -0.6, 0.45)}},
      {quadratic, QuadraticField{quadratic.value(t), quadratic.g + quadratic.H * t, quadratic.H}},
      {SineField{1.0, Vec3Param(0.7, 0.4, 0.5), 0.7},
       SineField{1.0, Vec3Param(0.7, 0.4, 0.5), 0.7 + 0.4 * 0.5 - 0.5}},
      {ExponentialField{0.5, Vec3Param(-1.0, 0.3, 0.8)},
       ExponentialField{0.5 * std::exp(0.3 * 0.5 - 0.8), Vec3Param(-1.0, 0.3, 0.8)}}};
  const Vec3 direction = Vec3(0.6, 0.0, 0.8);
  for (const auto& [field, moved] : fields) {
    for (const Operator op : {Operator::plain, Operator::difference}) {
      Scene off = scene_3d(4, 2);
      off.op = op;
      off.faces.points_per_face = 2;
      off.quantity = Gradient{field, direction};
      off.probes = PointProbes{{t, Vec3(0.3, 0.0, 0.0) + t, Vec3(0.9, 0.0, 0.0) + t}};
      Scene normal = off;
      normal.quantity = Gradient{moved, direction};
      normal.probes = NormalProbes{{0.0, 0.3, 0.9}};
      const auto a = evaluate(off).probes, b = evaluate(normal).probes;
      ASSERT_EQ(a.size(), b.size());
      for (std::size_t p = 0; p < a.size(); ++p) {
        const Tolerance tol{1e-14, 1e-13};
        EXPECT_EQ(a[p].position, off_probe_position(off, p));
        EXPECT_WITHIN(a[p].d_over_R, b[p].d_over_R, tol::kRoundOff);
        EXPECT_WITHIN(a[p].gamma, b[p].gamma, tol::kRoundOff);
        EXPECT_WITHIN(a[p].exact_gradient, b[p].exact_gradient, tol);
        EXPECT_WITHIN(*a[p].fluid.exact, *b[p].fluid.exact, tol) << p;
        EXPECT_WITHIN(*a[p].boundary.exact, *b[p].boundary.exact, tol) << p;
        EXPECT_WITHIN(*a[p].fluid.discrete, *b[p].fluid.discrete, tol) << p;
        EXPECT_WITHIN(*a[p].boundary.discrete, *b[p].boundary.discrete, tol) << p;
        EXPECT_EQ(a[p].cost.particles, b[p].cost.particles);
        EXPECT_EQ(a[p].cost.faces, b[p].cost.faces);
      }
    }
  }
}

TEST(Plane3dReferences, FluidPlusBoundaryIsTheGradientAtAProbeAnywhere) {
  // Probes off the axis, between lattice sites: F + B = grad phi . e to 1e-12.
  for (const Operator op : {Operator::plain, Operator::difference, Operator::symmetric}) {
    Scene s = scene_3d(5, 3);
    s.op = op;
    s.quantity = Gradient{AffineField{1.3, Vec3Param(0.8, -0.6, 0.45)}, Vec3(0.0, 0.6, 0.8)};
    s.probes = PointProbes{{Vec3(0.0, 0.37, -2.11), Vec3(0.41, 10.3, 7.9)}};
    for (const ProbeResult& p : evaluate(s).probes)
      EXPECT_WITHIN(p.fluid.exact.value() + p.boundary.exact.value(), -0.6 * 0.6 + 0.45 * 0.8,
                    tol::kReference)
          << to_string(op) << " at " << p.position.transpose();
  }
}

TEST(Plane3dReferences, FluidPlusBoundaryIsTheSmoothedGradientAwayFromTheWall) {
  // The divergence theorem: F + B = (1/gamma) int W d phi/dx, integrated separately.
  for (const FieldCase& c : general_fields()) {
    Scene s = scene_3d();
    s.quantity = Gradient{c.field};
    s.probes = NormalProbes{{0.0, 0.35, 0.8}};
    s.outputs = OutputSet{true, false, false, false, true};
    for (const ProbeResult& p : evaluate(s).probes) {
      const double smoothed = p.exact_gradient - error_value(p.E_smooth);
      const double scale = std::abs(p.fluid.exact.value()) + std::abs(p.boundary.exact.value());
      EXPECT_WITHIN(p.fluid.exact.value() + p.boundary.exact.value(), smoothed,
                    (Tolerance{1e-12 * scale, 0}))
          << c.name << ", d/R " << p.d_over_R;
    }
  }
}

// --- discrete sums ----------------------------------------------------------------------------

TEST(Plane3dSums, DifferenceFormVanishesOnAConstantField) {
  for (const double rdx : {1.0, 2.7, 6.0}) {
    for (const double rdl : {0.7, 2.0, 5.3}) {
      Scene s = scene_3d(rdx, rdl);
      s.quantity = Gradient{AffineField{3.7, Vec3Param::Zero()}};
      s.op = Operator::difference;
      s.particles.offset = Vec3(0.3, 0.1, 0.45);
      s.faces.offset = 0.2;
      s.faces.points_per_face = 2;
      s.probes = NormalProbes{{0.0, 0.4, 1.0}};
      s.outputs = OutputSet{true, false, false, false, false};
      for (const ProbeResult& p : evaluate(s).probes) {
        EXPECT_LE(std::abs(p.fluid.discrete.value()), kDifferenceFormZero) << rdx << " " << rdl;
        EXPECT_LE(std::abs(p.boundary.discrete.value()), kDifferenceFormZero) << rdx << " " << rdl;
        EXPECT_LE(std::abs(p.fluid.exact.value()), kDifferenceFormZero);
        EXPECT_LE(std::abs(p.boundary.exact.value()), kDifferenceFormZero);
      }
    }
  }
}

TEST(Plane3dSums, MatchABruteForceSumOverTheBoundingBox) {
  const RefKernel k{KernelType::wendland_c2, 1.0, 3};
  const Field field = general_fields().front().field;
  Scene s = scene_3d(5.3, 3.4);
  s.quantity = Gradient{field};
  s.particles.offset = Vec3(0.5, 0.2, 0.35);
  s.faces.offset = 0.25;
  s.faces.points_per_face = 2;
  s.outputs = OutputSet{true, false, false, false, false};
  for (const double d : {0.0, 0.37, 0.9}) {
    s.probes = NormalProbes{{d}};
    const ProbeResult p = evaluate(s).probes.at(0);
    const double dx = 1 / 5.3, dl = 1 / 3.4;
    long double fluid = 0;
    long long particles = 0;
    for (int i = -1; i <= 20; ++i)
      for (int j = -10; j <= 10; ++j)
        for (int m = -10; m <= 10; ++m) {
          const Vec3 x((i + 0.5) * dx, (j + 0.2) * dx, (m + 0.35) * dx);
          const double r = (Vec3(d, 0.0, 0.0) - x).norm();
          if (x.x() <= 0 || r >= 1) continue;
          fluid += field_value(field, x) * k.G(r) * (d - x.x()) * dx * dx * dx;
          ++particles;
        }
    const RefRule& g2 = ref_rule(2);
    long double boundary = 0;
    long long points = 0;
    for (int j = -5; j <= 5; ++j)
      for (int m = -5; m <= 5; ++m)
        for (int a = 0; a < 2; ++a)
          for (int b = 0; b < 2; ++b) {
            const double y = (j + 0.25) * dl + 0.5 * dl * g2.x[a];
            const double z = (m + 0.25) * dl + 0.5 * dl * g2.x[b];
            const double r = std::sqrt(d * d + y * y + z * z);
            if (r >= 1) continue;
            boundary -=
                field_value(field, Vec3(0.0, y, z)) * k.W(r) * 0.25 * dl * dl * g2.w[a] * g2.w[b];
            ++points;
          }
    const double gamma = p.gamma;
    EXPECT_WITHIN(p.fluid.discrete.value() * gamma, static_cast<double>(fluid), tol::kSameSum) << d;
    EXPECT_WITHIN(p.boundary.discrete.value() * gamma, static_cast<double>(boundary), tol::kSameSum)
        << d;
    EXPECT_EQ(p.cost.particles, particles) << d;
    EXPECT_EQ(particles_in_support(s, d), particles) << d;
    EXPECT_EQ(p.cost.faces, points) << d;
  }
}

// --- convergence at the wall ------------------------------------------------------------------

TEST(Plane3dConvergence, ParticleErrorIsSecondOrderAtTheWall) {
  const std::vector<double> n = {8, 16, 32, 64};
  std::vector<double> e;
  for (const double r : n) {
    Scene s = scene_3d(r);
    s.outputs = OutputSet{false, true, false, false, false};
    e.push_back(error_value(evaluate(s).probes.at(0).E_dx));
  }
  const ObservedOrders o = observed_orders(n, e);
  RecordProperty("E_dx_orders", to_string(o));
  EXPECT_NEAR(o.fitted, 2.0, kOrderTolerance) << to_string(o);
  for (const double local : o.local) EXPECT_NEAR(local, 2.0, kOrderTolerance) << to_string(o);
}

/// The face sum's order in 3D. In 2D the |t|^3 term of w makes the midpoint rule fourth
/// order; on the wall plane the same term is rho^3 in two variables, and a lattice sum of a
/// function homogeneous of degree 3 in 2 variables errs by h^(3 + 2): one order more.
constexpr double kFaceOrder3d = 5.0;

TEST(Plane3dConvergence, FaceErrorIsFifthOrderAtTheWall) {
  const std::vector<double> n = {2, 4, 8, 16, 32};
  std::vector<double> e;
  for (const double r : n) {
    Scene s = scene_3d(4, r);
    s.outputs = OutputSet{false, false, true, false, false};
    e.push_back(error_value(evaluate(s).probes.at(0).E_dl));
  }
  const ObservedOrders o = observed_orders(n, e);
  RecordProperty("E_dl_orders", to_string(o));
  EXPECT_NEAR(o.fitted, kFaceOrder3d, kOrderTolerance) << to_string(o);
  for (const double local : o.local)
    EXPECT_NEAR(local, kFaceOrder3d, kOrderTolerance) << to_string(o);
}

// --- Table I in 3D ----------------------------------------------------------------------------

TEST(Plane3dTable1, IsSolvedAndStable) {
  const std::vector<Scalar> rdx = {2, 2.5, 3, 3.5, 4};
  const auto rows = solve_table1(scene_3d(), rdx);
  ASSERT_EQ(rows.size(), rdx.size());
  Evaluator evaluator;  // the wall references once for every check below
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Table1Row& row = rows[i];
    SCOPED_TRACE("R/dx = " + std::to_string(row.R_over_dx) +
                 ", R/dl = " + std::to_string(row.R_over_dl));
    // Sane: more than one face per support radius, fewer faces than particles per radius.
    EXPECT_GT(row.R_over_dl, 1.0);
    EXPECT_LT(row.R_over_dl, row.R_over_dx);
    if (i > 0) {
      EXPECT_GT(row.R_over_dl, rows[i - 1].R_over_dl);  // monotone in R/dx
    }
    // The two errors are equal in magnitude there, and the faces were worse below it.
    Scene s = scene_3d(row.R_over_dx, row.R_over_dl);
    s.outputs = OutputSet{true, false, false, false, false};
    const ProbeResult p = evaluator.evaluate(s).probes.at(0);
    const double eps_dx = std::abs(p.fluid.exact.value() - p.fluid.discrete.value());
    EXPECT_WITHIN(std::abs(p.boundary.exact.value() - p.boundary.discrete.value()), eps_dx,
                  (Tolerance{0, 1e-6}));
    for (double r = 1.0; r < row.R_over_dl - 0.02; r += 0.05) {
      s.faces.R_over_dl = r;
      const ProbeResult q = evaluator.evaluate(s).probes.at(0);
      EXPECT_GT(std::abs(q.boundary.exact.value() - q.boundary.discrete.value()), eps_dx)
          << "R/dl = " << r;
    }
    RecordProperty("R_over_dl_at_R_over_dx_" + std::to_string(row.R_over_dx),
                   std::to_string(row.R_over_dl));
  }
}

// --- what 3D accepts and refuses --------------------------------------------------------------

TEST(Plane3dValidation, RefusesWhatIsNotImplementedInThreeDimensions) {
  Scene s = scene_3d();
  s.particles.disorder.sigma = 1.5;  // above R
  try {
    validate(s);
    ADD_FAILURE() << "sigma above R in 3D was accepted";
  } catch (const InvalidScene& e) {
    EXPECT_EQ(e.key(), "particles.disorder.sigma") << e.what();
  }
  s = scene_3d();
  s.probes = PointProbes{{Vec3(0.5, 0.0, 0.0), Vec3(-1e-9, 3.0, 1.0)}};
  try {
    validate(s);
    ADD_FAILURE() << "a probe behind the wall was accepted";
  } catch (const InvalidScene& e) {
    EXPECT_EQ(e.key(), "probes.points[1]") << e.what();
  }
  s = scene_3d();
  s.dimension = 4;
  EXPECT_THROW(validate(s), InvalidScene);
  s = scene_3d();
  s.particles.offset = Vec3(0.5, 0.0, std::nan(""));
  EXPECT_THROW(validate(s), InvalidScene);
}

// --- disorder in 3D -----------------------------------------------------------------------------

TEST(Plane3dDisorder, OneRealizationIsTheSumOverTheDisplacedSitesComputedHere) {
  // Every site within R + 8 sigma of the probe, displaced by the documented draws (y, z, then x,
  // x redrawn while it is not in the fluid, 64 draws at most before the particle stays on its
  // site), summed here by brute force.
  Scene s = scene_3d(4, 4);
  s.quantity = Gradient{QuadraticField{1.0, Vec3Param(1, 0.5, -0.3), Mat3Param::Identity()}};
  s.particles.disorder = {0.1, SigmaRelativeTo::dx, 3, 1};
  for (const double d_over_R : {0.0, 0.4}) {
    s.probes = NormalProbes{{d_over_R}};
    const ProbeResult p = evaluate(s).probes.at(0);
    const double R = 1.0, dx = 0.25, sigma = 0.025, reach = R + 8 * sigma, d = d_over_R;
    const WendlandC2 kernel(R, 3);
    const auto& f = std::get<QuadraticField>(std::get<Gradient>(s.quantity).field);
    double sum = 0;
    long long inside = 0;
    for (int i = 0; i <= 8; ++i) {
      const double xs = (i + 0.5) * dx;
      if (std::abs(xs - d) >= reach) continue;
      for (int k = -8; k <= 8; ++k) {
        for (int m = -8; m <= 8; ++m) {
          const double ys = k * dx, zs = m * dx;
          if ((xs - d) * (xs - d) + ys * ys + zs * zs >= reach * reach) continue;
          detail::SiteRandom random(3, 0, 3, i, k, m);
          double y = ys + sigma * random.normal(), z = zs + sigma * random.normal();
          double x = xs + sigma * random.normal();
          for (int draws = 1; !(x > 0); ++draws) {
            if (draws == 64) {
              x = xs, y = ys, z = zs;
              break;
            }
            x = xs + sigma * random.normal();
          }
          const double r = std::sqrt((d - x) * (d - x) + y * y + z * z);
          if (r < R) ++inside;
          sum += f.value(x, y, z) * kernel.grad_factor(r) * (d - x);
        }
      }
    }
    sum *= dx * dx * dx;
    EXPECT_NEAR(p.fluid.discrete.value() * p.gamma, sum, 1e-13 * std::abs(sum))
        << "d/R " << d_over_R;
    EXPECT_EQ(p.cost.particles, inside);
  }
}

TEST(Plane3dDisorder, VanishingDisorderIsTheOrderedLatticeAndASeedIsReproducible) {
  Scene ordered = scene_3d(8, 4);
  ordered.probes = NormalProbes{{0.0, 0.5}};
  Scene tiny = ordered;
  tiny.particles.disorder = {1e-9, SigmaRelativeTo::dx, 1, 4};
  const auto a = evaluate(ordered).probes, b = evaluate(tiny).probes;
  for (std::size_t p = 0; p < a.size(); ++p) {
    EXPECT_NEAR(b[p].fluid.discrete.value(), a[p].fluid.discrete.value(),
                1e-7 * std::abs(a[p].fluid.exact.value()));
    ASSERT_TRUE(b[p].E_dx && b[p].E_dx->stats);
    EXPECT_EQ(b[p].E_dx->stats->count, 4);
  }
  Scene s = ordered;
  s.particles.disorder = {0.05, SigmaRelativeTo::R, 11, 3};
  const double first = evaluate(s).probes[0].fluid.discrete.value();
  EXPECT_EQ(evaluate(s).probes[0].fluid.discrete.value(), first);  // bitwise
  s.particles.disorder.seed = 12;
  EXPECT_NE(evaluate(s).probes[0].fluid.discrete.value(), first);
}

TEST(Plane3dValidation, SupportOfFourMillionParticlesIsWithinTheCap) {
  // R/dx = 128: 4.4e6 particles per support, streamed (nothing stored), under the 1e8 cap;
  // the cap refuses R/dx = 400 (1.3e8) before any work.
  Scene s = scene_3d(128);
  EXPECT_NO_THROW(validate(s));
  s.particles.R_over_dx = 400;
  try {
    validate(s);
    ADD_FAILURE() << "R/dx = 400 in 3D was accepted";
  } catch (const InvalidScene& e) {
    EXPECT_EQ(e.key(), "particles.R_over_dx") << e.what();
  }
}

}  // namespace
}  // namespace sphbim::test
