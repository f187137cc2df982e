// Polygonal walls (polygon_wall.hpp): geometry and validation, and gamma / grad gamma against
// the planar closed form, against the tests' own quadrature of int W over the fluid (polar
// coordinates about the point, exact radial antiderivative typed from formulas.md's w, adaptive
// in the angle between the exact break angles), against finite differences, and for the
// identities: vertex value theta/(2 pi), continuity, complement, scale and translation.
#include "sphbim/polygon_wall.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <tuple>
#include <vector>

#include "numerics/quadrature.hpp"
#include "sphbim/kernel.hpp"
#include "sphbim/wall.hpp"
#include "tolerance.hpp"

namespace sphbim::test {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

namespace ptol {
/// The half plane built from segments against the planar factor (the 1e-14).
inline constexpr Tolerance kHalfPlane{1e-14, 0};
/// 1 - gamma of the half plane against the planar tail, relative (tolerance.hpp's kTail).
inline constexpr Tolerance kHalfPlaneTail{1e-15, 1e-10};
/// Against the independent polar quadrature. The issue asks 1e-9; the two agree to ~1e-15,
/// so the bound is set where a real discrepancy would show.
inline constexpr Tolerance kQuadrature{1e-13, 0};
/// Values the geometry fixes exactly (theta / (2 pi) at a bare vertex, 1 far from the wall).
inline constexpr Tolerance kExact{4 * kEps, 0};
/// Scale (1e+-6) and dyadic translation (1e6): round-off of O(1) numbers only.
inline constexpr Tolerance kScaled{1e-14, 0};
}  // namespace ptol

Vec2 unit(double angle) {
  return Vec2(std::cos(angle), std::sin(angle));
}
double cross2(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// ---------------------------------------------------------------------------------------------
// The tests' own reference: gamma(x) = int_0^{2 pi} sum over fluid intervals of the ray
// [M(r_b) - M(r_a)] dphi, M(r) = (7/pi) int_0^{r/R} w(u) u du exact, w(u) = (1-u)^4 (1+4u).

double ref_M(double u) {
  const double pi = 3.141592653589793238462643383279502884;
  const double u2 = u * u;
  return 7.0 / pi * u2 * (0.5 + u2 * (-2.5 + u * (4.0 + u * (-2.5 + u * 4.0 / 7.0))));
}

/// A straight wall piece of the reference geometry: a + s t, s in [lo, hi].
struct RefLine {
  Vec2 a, t;
  double lo, hi;
};

/// A boundary circle |y - c| = radius (for the exact circle).
struct RefCircle {
  Vec2 c;
  double radius;
};

struct RefGeometry {
  std::vector<RefLine> lines;
  std::vector<RefCircle> circles;
  std::function<bool(const Vec2&)> fluid;  ///< analytic membership, typed by each test
};

/// Segments of an open polyline continued by rays, built here from the vertices.
std::vector<RefLine> ref_lines_open(const std::vector<Vec2>& v) {
  std::vector<RefLine> lines;
  for (std::size_t i = 0; i + 1 < v.size(); ++i) {
    const Vec2 e = v[i + 1] - v[i];
    lines.push_back({v[i], e.normalized(), 0.0, e.norm()});
  }
  const Vec2 first = lines.front().t, last = lines.back().t;
  lines.push_back({v.front(), first, -kInf, 0.0});
  lines.push_back({v.back(), last, 0.0, kInf});
  return lines;
}

std::vector<RefLine> ref_lines_closed(const std::vector<Vec2>& v) {
  std::vector<RefLine> lines;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Vec2 e = v[(i + 1) % v.size()] - v[i];
    lines.push_back({v[i], e.normalized(), 0.0, e.norm()});
  }
  return lines;
}

/// Distances r in (0, R) where the ray x + r u meets the boundary.
std::vector<double> ref_hits(const RefGeometry& g, const Vec2& x, const Vec2& u, double R) {
  std::vector<double> r;
  for (const RefLine& l : g.lines) {
    const double den = cross2(u, l.t);
    if (den == 0.0) continue;
    const Vec2 w = l.a - x;
    const double rr = cross2(w, l.t) / den, s = cross2(w, u) / den;
    if (rr > 0 && rr < R && s >= l.lo && s <= l.hi) r.push_back(rr);
  }
  for (const RefCircle& c : g.circles) {
    const Vec2 w = x - c.c;
    const double b = w.dot(u), disc = b * b - (w.squaredNorm() - c.radius * c.radius);
    if (disc <= 0) continue;
    for (const double rr : {-b - std::sqrt(disc), -b + std::sqrt(disc)}) {
      if (rr > 0 && rr < R) r.push_back(rr);
    }
  }
  std::sort(r.begin(), r.end());
  return r;
}

/// Angles (seen from x) where the radial structure can change: piece ends, piece directions,
/// and where the boundary meets the support circle.
std::vector<double> ref_break_angles(const RefGeometry& g, const Vec2& x, double R) {
  std::vector<double> a;
  auto add = [&](const Vec2& v) {
    if (v.norm() > 0) a.push_back(std::atan2(v.y(), v.x()));
  };
  for (const RefLine& l : g.lines) {
    if (std::isfinite(l.lo)) add(l.a + l.lo * l.t - x);
    if (std::isfinite(l.hi)) add(l.a + l.hi * l.t - x);
    add(l.t);
    add(-l.t);
    const Vec2 w = l.a - x;
    const double b = w.dot(l.t), disc = b * b - (w.squaredNorm() - R * R);
    if (disc < 0) continue;
    for (const double s : {-b - std::sqrt(disc), -b + std::sqrt(disc)}) {
      if (s >= l.lo && s <= l.hi) add(w + s * l.t);
    }
  }
  for (const RefCircle& c : g.circles) {
    const Vec2 w = x - c.c;
    const double q = (c.radius * c.radius - w.squaredNorm() - R * R) / (2 * R * w.norm());
    if (std::abs(q) > 1) continue;
    const double base = std::atan2(w.y(), w.x()), half = std::acos(q);
    for (const double phi : {base + half, base - half}) a.push_back(std::remainder(phi, 2 * kPi));
  }
  a.push_back(-kPi);
  a.push_back(kPi);
  std::sort(a.begin(), a.end());
  a.erase(std::unique(a.begin(), a.end()), a.end());
  return a;
}

double ref_gamma(const RefGeometry& g, const Vec2& x, double R) {
  auto radial = [&](double phi) {
    const Vec2 u = unit(phi);
    std::vector<double> r = ref_hits(g, x, u, R);
    r.insert(r.begin(), 0.0);
    r.push_back(R);
    double sum = 0;
    for (std::size_t k = 0; k + 1 < r.size(); ++k) {
      if (g.fluid(x + 0.5 * (r[k] + r[k + 1]) * u)) sum += ref_M(r[k + 1] / R) - ref_M(r[k] / R);
    }
    return sum;
  };
  const std::vector<double> a = ref_break_angles(g, x, R);
  double total = 0;
  for (std::size_t k = 0; k + 1 < a.size(); ++k) {
    if (!(a[k + 1] > a[k])) continue;
    const auto q = integrate_adaptive(radial, a[k], a[k + 1], 1e-14, 1e-17, 20000);
    EXPECT_TRUE(q.converged) << "reference quadrature on [" << a[k] << ", " << a[k + 1] << "]";
    total += q.value;
  }
  return total;
}

// ---------------------------------------------------------------------------------------------
// Scenes

WendlandC2 c2(double R = 1.0) {
  return WendlandC2(R, 2);
}

PolygonWallFactor factor(const PolygonWall& wall, const Vec2& x, double R = 1.0) {
  return polygon_wall_factor(wall, c2(R), x);
}
double gamma_at(const PolygonWall& wall, const Vec2& x, double R = 1.0) {
  return factor(wall, x, R).gamma;
}

/// The fluid wedge 0 < angle < theta about the origin, walls as rays (vertex at index 1).
std::vector<Vec2> wedge_vertices(double theta) {
  return {4.0 * unit(theta), Vec2(0, 0), Vec2(4, 0)};
}
RefGeometry wedge_reference(double theta) {
  const Vec2 edge = unit(theta);
  return {ref_lines_open(wedge_vertices(theta)), {}, [theta, edge](const Vec2& y) {
            const bool left_of_x_axis = y.y() > 0, right_of_edge = cross2(y, edge) > 0;
            return theta <= kPi ? (left_of_x_axis && right_of_edge)
                                : (left_of_x_axis || right_of_edge);
          }};
}

/// The solid quadrant x < 0, y < 0; the fluid wraps 270 degrees around its corner (vertex 1).
std::vector<Vec2> reflex_vertices() {
  return {Vec2(-4, 0), Vec2(0, 0), Vec2(0, -4)};
}
RefGeometry reflex_reference() {
  return {
      ref_lines_open(reflex_vertices()), {}, [](const Vec2& y) { return y.x() > 0 || y.y() > 0; }};
}

/// A convex step of height h: fluid y > 0, and y > -h for x > 0. Vertices 1 (270 degrees)
/// and 2 (90 degrees).
std::vector<Vec2> step_vertices(double h) {
  return {Vec2(-4, 0), Vec2(0, 0), Vec2(0, -h), Vec2(4, -h)};
}
RefGeometry step_reference(double h) {
  return {ref_lines_open(step_vertices(h)), {}, [h](const Vec2& y) {
            return y.y() > 0 || (y.x() > 0 && y.y() > -h);
          }};
}

/// Regular N-gon inscribed in the circle of radius rc about the origin, counter-clockwise,
/// a vertex at angle 0.
std::vector<Vec2> ngon(int n, double rc) {
  std::vector<Vec2> v;
  for (int k = 0; k < n; ++k) v.push_back(rc * unit(2 * kPi * k / n));
  return v;
}

// ---------------------------------------------------------------------------------------------
// Geometry and validation

TEST(PolygonWallGeometry, OrientationAreaAnglesAndSides) {
  const auto square = std::vector<Vec2>{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  const PolygonWall inside = PolygonWall::closed(square, FluidSide::inside);
  EXPECT_WITHIN(inside.signed_area(), 1.0, tol::kRoundOff);
  EXPECT_TRUE(inside.contains(Vec2(0.5, 0.5)));
  EXPECT_FALSE(inside.contains(Vec2(1.5, 0.5)));
  EXPECT_FALSE(inside.contains(Vec2(1.0, 0.5)));  // on the wall
  EXPECT_WITHIN(inside.signed_distance(Vec2(0.5, 0.25)), 0.25, tol::kRoundOff);
  EXPECT_WITHIN(inside.signed_distance(Vec2(2.0, 2.0)), -std::sqrt(2.0), tol::kRoundOff);
  for (int v = 0; v < 4; ++v) EXPECT_WITHIN(inside.fluid_angle(v), kPi / 2, tol::kRoundOff);
  EXPECT_EQ(inside.pieces().size(), 4u);

  const auto reversed = std::vector<Vec2>(square.rbegin(), square.rend());
  const PolygonWall outside = PolygonWall::closed(reversed, FluidSide::outside);
  EXPECT_WITHIN(outside.signed_area(), -1.0, tol::kRoundOff);
  EXPECT_FALSE(outside.contains(Vec2(0.5, 0.5)));
  EXPECT_TRUE(outside.contains(Vec2(1.5, 0.5)));
  EXPECT_TRUE(outside.contains(Vec2(2.0, 2.0)));  // nearest feature a vertex
  for (int v = 0; v < 4; ++v) EXPECT_WITHIN(outside.fluid_angle(v), 1.5 * kPi, tol::kRoundOff);

  const PolygonWall reflex = PolygonWall::open(reflex_vertices());
  EXPECT_EQ(reflex.pieces().size(), 4u);  // two segments, two rays
  EXPECT_WITHIN(reflex.signed_area(), 0.0, tol::kRoundOff);
  EXPECT_WITHIN(reflex.fluid_angle(0), kPi, tol::kRoundOff);  // where the ray continues
  EXPECT_WITHIN(reflex.fluid_angle(1), 1.5 * kPi, tol::kRoundOff);
  EXPECT_TRUE(reflex.contains(Vec2(0.3, 0.4)));
  EXPECT_WITHIN(reflex.distance(Vec2(0.3, 0.4)), 0.5, tol::kRoundOff);
  EXPECT_FALSE(reflex.contains(Vec2(-0.3, -0.4)));
  EXPECT_WITHIN(reflex.signed_distance(Vec2(-0.3, -0.4)), -0.3, tol::kRoundOff);
  EXPECT_TRUE(reflex.contains(Vec2(-100, 1e-3)));  // beyond the vertices: the rays
  EXPECT_FALSE(reflex.contains(Vec2(-100, -1e-3)));
  EXPECT_WITHIN(reflex.distance(Vec2(-100, -1e-3)), 1e-3, tol::kRoundOff);

  for (const double theta : {10.0, 45.0, 170.0, 300.0}) {
    const PolygonWall w = PolygonWall::open(wedge_vertices(theta * kPi / 180));
    EXPECT_WITHIN(w.fluid_angle(1), theta * kPi / 180, tol::kRoundOff) << theta;
  }
}

struct Refusal {
  std::string name;
  std::function<void()> build;
  std::string key, reason;  ///< expected key, and a piece of the reason
};

void PrintTo(const Refusal& r, std::ostream* os) {
  *os << r.name;
}

class PolygonWallValidation : public ::testing::TestWithParam<Refusal> {};

TEST_P(PolygonWallValidation, RefusesWithKeyAndReason) {
  const Refusal& r = GetParam();
  try {
    r.build();
    FAIL() << "accepted";
  } catch (const InvalidScene& e) {
    EXPECT_EQ(e.key(), r.key) << e.what();
    EXPECT_NE(std::string(e.what()).find(r.reason), std::string::npos) << e.what();
  }
}

const double kNaN = std::numeric_limits<double>::quiet_NaN();
using V = std::vector<Vec2>;

INSTANTIATE_TEST_SUITE_P(
    PolygonWall, PolygonWallValidation,
    ::testing::Values(
        Refusal{"OneVertex",
                [] {
                  PolygonWall::open(V{{0, 0}});
                },
                "wall.vertices", "at least 2"},
        Refusal{"ClosedTwoVertices",
                [] {
                  PolygonWall::closed(V{{0, 0}, {1, 0}}, FluidSide::inside);
                },
                "wall.vertices", "at least 3"},
        Refusal{"NaN",
                [] {
                  PolygonWall::open(V{{0, 0}, {1, kNaN}});
                },
                "wall.vertices[1]", "finite"},
        Refusal{"Infinite",
                [] {
                  PolygonWall::open(V{{0, 0}, {1, 1}, {kInf, 2}});
                },
                "wall.vertices[2]", "finite"},
        Refusal{"ZeroLength",
                [] {
                  PolygonWall::open(V{{0, 0}, {1, 0}, {1, 0}, {2, 1}});
                },
                "wall.vertices[2]", "zero-length"},
        Refusal{"ClosingVertexRepeated",
                [] {
                  PolygonWall::closed(V{{0, 0}, {1, 0}, {0, 1}, {0, 0}}, FluidSide::inside);
                },
                "wall.vertices[0]", "does not repeat vertex 0"},
        Refusal{"FoldsBack",
                [] {
                  PolygonWall::open(V{{0, 0}, {2, 0}, {1, 0}});
                },
                "wall.vertices[1]", "folds back"},
        Refusal{"BowTie",
                [] {
                  PolygonWall::closed(V{{0, 0}, {1, 1}, {1, 0}, {0, 1}}, FluidSide::inside);
                },
                "wall.vertices", "intersects itself"},
        Refusal{"VertexOnASegment",
                [] {
                  PolygonWall::open(V{{0, 0}, {2, 0}, {2, 1}, {1, 0}, {1, -1}});
                },
                "wall.vertices", "intersects itself"},
        Refusal{"CollinearOverlap",
                [] {
                  PolygonWall::closed(V{{0, 0}, {3, 0}, {3, 1}, {2, 0}, {1, 0}, {1, -1}},
                                      FluidSide::outside);
                },
                "wall.vertices", "intersects itself"},
        Refusal{"RayCrossesASegment",
                [] {
                  PolygonWall::open(V{{0, 0}, {4, 0}, {4, 2}, {3, 1}});
                },
                "wall.vertices", "the ray starting at vertex 3 meets segment 0-1"},
        Refusal{"RaysCross",
                [] {
                  PolygonWall::open(V{{0, 0}, {1, 0}, {1, 2}, {0, 1.5}});
                },
                "wall.vertices", "the ray ending at vertex 0 meets the ray starting at vertex 3"},
        Refusal{"ClockwiseButInside",
                [] {
                  PolygonWall::closed(V{{0, 0}, {0, 1}, {1, 1}, {1, 0}}, FluidSide::inside);
                },
                "wall.fluid", "clockwise"},
        Refusal{"CounterClockwiseButOutside",
                [] {
                  PolygonWall::closed(V{{0, 0}, {1, 0}, {1, 1}, {0, 1}}, FluidSide::outside);
                },
                "wall.fluid", "counter-clockwise"},
        Refusal{"KeyPrefix",
                [] {
                  PolygonWall::open(V{{0, 0}}, "walls[2]");
                },
                "walls[2].vertices", "at least 2"}),
    [](const ::testing::TestParamInfo<Refusal>& p) { return p.param.name; });

TEST(PolygonWallValidationKernel, RefusesOtherKernels) {
  const PolygonWall wall = PolygonWall::open(V{{0, 1}, {0, -1}});
  try {
    polygon_wall_factor(wall, make_kernel(KernelType::wendland_c4, 1.0, 2), Vec2(0.5, 0));
    FAIL() << "accepted";
  } catch (const InvalidScene& e) {
    EXPECT_EQ(e.key(), "kernel.type");
  }
  EXPECT_THROW(polygon_wall_factor(wall, WendlandC2(1.0, 3), Vec2(0.5, 0)), InvalidScene);
  EXPECT_THROW(polygon_wall_factor(wall, c2(), Vec2(kNaN, 0)), std::invalid_argument);
  // The Kernel overload gives the same numbers as the typed one.
  const auto a =
      polygon_wall_factor(wall, make_kernel(KernelType::wendland_c2, 1.0, 2), Vec2(0.3, 0));
  EXPECT_WITHIN(a.gamma, factor(wall, Vec2(0.3, 0)).gamma, tol::kRoundOff);
}

// ---------------------------------------------------------------------------------------------
// The half plane x > 0 built from segments

struct HalfPlaneScene {
  std::string name;
  std::function<PolygonWall()> build;
};
void PrintTo(const HalfPlaneScene& s, std::ostream* os) {
  *os << s.name;
}

std::vector<Vec2> collinear_wall(double from, double to, double step) {
  std::vector<Vec2> v;
  for (double y = from; y >= to; y -= step) v.emplace_back(0.0, y);
  return v;
}

const std::vector<double> kDistances = {
    0.0, 1e-300, 1e-14, 1e-8, 1e-3, 0.01, 0.1,   0.125,    0.25 - 1e-12, 0.25, 0.3,
    0.5, 0.6,    0.75,  0.76, 0.9,  0.99, 0.999, 1 - 1e-8, 1 - 1e-14,    1.0,  1.5};

class PolygonWallHalfPlane : public ::testing::TestWithParam<HalfPlaneScene> {};

TEST_P(PolygonWallHalfPlane, EqualsThePlanarFactor) {
  const PolygonWall wall = GetParam().build();
  for (const double R : {1.0, 2.5}) {
    const Kernel kernel = make_kernel(KernelType::wendland_c2, R, 2);
    for (const double delta : kDistances) {
      for (const double y : {0.0, 0.3125 * R}) {
        const WallFactor plane = plane_wall_factor(kernel, delta);
        const PolygonWallFactor f = factor(wall, Vec2(delta * R, y), R);
        SCOPED_TRACE("R = " + std::to_string(R) + ", delta = " + std::to_string(delta) +
                     ", y = " + std::to_string(y));
        EXPECT_WITHIN(f.gamma, plane.gamma, ptol::kHalfPlane);
        EXPECT_WITHIN(f.one_minus_gamma, plane.one_minus_gamma, ptol::kHalfPlaneTail);
        EXPECT_WITHIN(R * f.grad_gamma.x(), R * plane.grad_gamma_normal, ptol::kHalfPlane);
        EXPECT_WITHIN(R * f.grad_gamma.y(), 0.0, ptol::kHalfPlane);
        if (delta <= 0.75) {
          EXPECT_WITHIN(f.gamma, gamma_plane_2d_c2_closed_form(delta), ptol::kHalfPlane);
        }
        // Outside the fluid, gamma is the kernel mass in the fluid: the complement.
        const PolygonWallFactor g = factor(wall, Vec2(-delta * R, y), R);
        EXPECT_WITHIN(g.gamma, plane.one_minus_gamma, ptol::kHalfPlaneTail);
        EXPECT_WITHIN(g.one_minus_gamma, plane.gamma, ptol::kHalfPlane);
        EXPECT_WITHIN(R * g.grad_gamma.x(), R * plane.grad_gamma_normal, ptol::kHalfPlane);
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    PolygonWall, PolygonWallHalfPlane,
    ::testing::Values(
        HalfPlaneScene{"TwoVertices",
                       [] {
                         return PolygonWall::open(V{{0, 1}, {0, -1}});
                       }},
        HalfPlaneScene{"LongStraightPolyline",
                       [] {
                         return PolygonWall::open(V{{0, 1000}, {0, -1000}});
                       }},
        HalfPlaneScene{"CollinearVertices",
                       [] { return PolygonWall::open(collinear_wall(20, -20, 0.125)); }},
        HalfPlaneScene{
            "UnevenCollinearVertices",
            [] {
              return PolygonWall::open(
                  V{{0, 9}, {0, 0.3125}, {0, 0.25}, {0, 0}, {0, -0.0625}, {0, -0.7}, {0, -9}});
            }},
        HalfPlaneScene{"SideOfALargeRectangle",
                       [] {
                         return PolygonWall::closed(V{{0, 32}, {0, -32}, {64, -32}, {64, 32}},
                                                    FluidSide::inside);
                       }},
        HalfPlaneScene{"SideOfALargeObstacle",
                       [] {
                         return PolygonWall::closed(V{{0, 32}, {0, -32}, {-64, -32}, {-64, 32}},
                                                    FluidSide::outside);
                       }}),
    [](const ::testing::TestParamInfo<HalfPlaneScene>& p) { return p.param.name; });

TEST(PolygonWallHalfPlaneSlanted, RotatedWallEqualsThePlanarFactor) {
  for (const double angle : {0.1, 0.7, 2.0, -2.9}) {
    const Vec2 t = unit(angle), n(-t.y(), t.x());
    const PolygonWall wall = PolygonWall::open(V{Vec2(-3.0 * t), Vec2(0.4 * t), Vec2(5.0 * t)});
    for (const double delta : {0.0, 0.05, 0.3, 0.8, 0.999}) {
      const WallFactor plane =
          plane_wall_factor(make_kernel(KernelType::wendland_c2, 1.0, 2), delta);
      const PolygonWallFactor f = factor(wall, delta * n + 0.2 * t);
      EXPECT_WITHIN(f.gamma, plane.gamma, ptol::kHalfPlane) << angle << " " << delta;
      EXPECT_WITHIN(f.grad_gamma.dot(n), plane.grad_gamma_normal, ptol::kHalfPlane);
      EXPECT_WITHIN(f.grad_gamma.dot(t), 0.0, ptol::kHalfPlane);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Corners, wedges, a step: against the independent quadrature

struct CornerCase {
  std::string name;
  std::vector<Vec2> vertices;
  RefGeometry reference;
  std::vector<Vec2> points;
};
void PrintTo(const CornerCase& c, std::ostream* os) {
  *os << c.name;
}

class PolygonWallQuadrature : public ::testing::TestWithParam<CornerCase> {};

TEST_P(PolygonWallQuadrature, MatchesThePolarQuadrature) {
  const CornerCase& c = GetParam();
  const PolygonWall wall = PolygonWall::open(c.vertices);
  double worst = 0;
  for (const Vec2& x : c.points) {
    const double ref = ref_gamma(c.reference, x, 1.0);
    const PolygonWallFactor f = factor(wall, x);
    EXPECT_WITHIN(f.gamma, ref, ptol::kQuadrature) << "x = " << x.transpose();
    EXPECT_WITHIN(f.one_minus_gamma, 1.0 - ref, ptol::kQuadrature) << "x = " << x.transpose();
    worst = std::max(worst, std::abs(f.gamma - ref));
  }
  RecordProperty("worst_abs_error", std::to_string(worst));
  std::printf("[ %s ] worst |gamma - quadrature| = %.2e over %zu points\n", c.name.c_str(), worst,
              c.points.size());
}

std::vector<Vec2> wedge_points(double theta) {
  std::vector<Vec2> p;
  for (const double f : {0.5, 0.2, 0.8, 0.02})
    for (const double r : {0.01, 0.1, 0.3, 0.7, 1.0, 1.6, 5.0}) p.push_back(r * unit(f * theta));
  p.emplace_back(0, 0);  // the vertex
  return p;
}

std::vector<CornerCase> corner_cases() {
  std::vector<CornerCase> cases;
  cases.push_back(
      {"RightAngle", wedge_vertices(kPi / 2), wedge_reference(kPi / 2), wedge_points(kPi / 2)});
  {
    std::vector<Vec2> p = {{0.1, 0.1},    {0.3, 0.05},  {0.5, 0.5},  {-0.3, 0.2},  {0.2, -0.3},
                           {-0.05, 0.05}, {0.4, -0.01}, {-0.5, 0.5}, {-0.9, 0.02}, {0.02, -0.9},
                           {0.7, 0.7},    {0, 0},       {-0.2, 0},   {0, -0.3},    {0.3, 0}};
    for (const double r : {0.01, 0.2, 0.6, 0.95}) p.push_back(r * unit(kPi / 4));
    cases.push_back({"ReflexRightAngle", reflex_vertices(), reflex_reference(), p});
  }
  for (const double deg : {10.0, 30.0, 60.0, 135.0, 170.0, 200.0, 315.0}) {
    const double th = deg * kPi / 180;
    cases.push_back({"Wedge" + std::to_string(static_cast<int>(deg)), wedge_vertices(th),
                     wedge_reference(th), wedge_points(th)});
  }
  {
    const double h = 0.3;
    std::vector<Vec2> p = {{0, 0},       {0, -h},       {-0.2, 0.1},       {0.1, 0.05},
                           {0.1, -0.1},  {0.05, -0.25}, {0.5, -0.2},       {-0.5, 0.3},
                           {0.3, 0.3},   {-0.05, 0.01}, {0.01, -h + 1e-3}, {0.8, -0.29},
                           {-0.9, 0.01}, {0, 0.5},      {0.2, -h}};
    cases.push_back({"ConvexStep", step_vertices(h), step_reference(h), p});
  }
  {
    const double h = 0.05;  // a step much lower than the support
    std::vector<Vec2> p = {{0, 0}, {0, -h}, {0.01, -0.02}, {0.3, 0.1}, {-0.1, 0.02}, {0.6, -0.04}};
    cases.push_back({"LowStep", step_vertices(h), step_reference(h), p});
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(PolygonWall, PolygonWallQuadrature, ::testing::ValuesIn(corner_cases()),
                         [](const ::testing::TestParamInfo<CornerCase>& p) {
                           return p.param.name;
                         });

// ---------------------------------------------------------------------------------------------
// The vertex case: theta / (2 pi) plus the hidden mass of the other pieces, and its limit

TEST(PolygonWallVertex, BareVertexIsTheWedgeFraction) {
  for (const double deg : {10.0, 30.0, 90.0, 135.0, 180.0, 200.0, 270.0, 315.0, 350.0}) {
    const double th = deg * kPi / 180;
    const PolygonWall wall = PolygonWall::open(wedge_vertices(th));
    const PolygonWallFactor f = factor(wall, Vec2(0, 0));
    EXPECT_WITHIN(f.gamma, th / (2 * kPi), ptol::kExact) << deg;
    EXPECT_WITHIN(f.one_minus_gamma, 1 - th / (2 * kPi), ptol::kExact) << deg;
  }
  // 270 degrees about the solid quadrant, and on a straight vertex of a collinear wall.
  EXPECT_WITHIN(gamma_at(PolygonWall::open(reflex_vertices()), Vec2(0, 0)), 0.75, ptol::kExact);
  EXPECT_WITHIN(gamma_at(PolygonWall::open(collinear_wall(4, -4, 0.5)), Vec2(0, 0.5)), 0.5,
                ptol::kExact);
}

TEST(PolygonWallVertex, StepVertexIsTheWedgeFractionMinusTheHiddenMass) {
  // At the top corner of a step of height h the fluid wedge is 270 degrees and the lower
  // floor hides the kernel mass of the quadrant {x > 0, y < -h}: the reference integrates it.
  const double h = 0.3;
  RefGeometry quadrant{{}, {}, [h](const Vec2& y) { return y.x() > 0 && y.y() < -h; }};
  quadrant.lines = {{Vec2(0, -h), Vec2(0, -1), 0, kInf}, {Vec2(0, -h), Vec2(1, 0), 0, kInf}};
  const double mass = ref_gamma(quadrant, Vec2(0, 0), 1.0);
  const PolygonWall step = PolygonWall::open(step_vertices(h));
  EXPECT_WITHIN(gamma_at(step, Vec2(0, 0)), 0.75 - mass, ptol::kQuadrature);
  EXPECT_WITHIN(step.fluid_angle(1), 1.5 * kPi, tol::kRoundOff);
  EXPECT_WITHIN(step.fluid_angle(2), 0.5 * kPi, tol::kRoundOff);
}

/// gamma(V + eps b) - gamma(V) - eps b . grad gamma(V) = O(eps^2): gamma is continuous (and
/// differentiable) into the vertex from inside, along the bisector b of the fluid wedge.
void expect_vertex_limit(const PolygonWall& wall, int vertex, const std::string& name) {
  const Vec2 corner = wall.vertices()[vertex];
  const Vec2 t_out = (wall.vertices()[vertex + 1] - corner).normalized();
  const Vec2 b = unit(std::atan2(t_out.y(), t_out.x()) + 0.5 * wall.fluid_angle(vertex));
  ASSERT_TRUE(wall.contains(corner + 1e-3 * b)) << name;
  const PolygonWallFactor at = factor(wall, corner);
  std::vector<double> errors;
  for (const double eps : {1e-2, 1e-3, 1e-4}) {
    errors.push_back(
        std::abs(gamma_at(wall, corner + eps * b) - at.gamma - eps * b.dot(at.grad_gamma)));
  }
  for (std::size_t k = 0; k + 1 < errors.size(); ++k) {
    EXPECT_NEAR(std::log10(errors[k] / errors[k + 1]), 2.0, kOrderTolerance)
        << name << ": remainder " << errors[k] << " -> " << errors[k + 1];
  }
  for (const double eps : {1e-8, 1e-12, 1e-15, 1e-300}) {
    EXPECT_WITHIN(gamma_at(wall, corner + eps * b), at.gamma, (Tolerance{4 * kEps + 2 * eps, 0}))
        << name << ", eps = " << eps;
  }
}

TEST(PolygonWallVertex, LimitAlongTheBisectorIsTheVertexValue) {
  expect_vertex_limit(PolygonWall::open(wedge_vertices(kPi / 2)), 1, "90 degrees");
  expect_vertex_limit(PolygonWall::open(reflex_vertices()), 1, "270 degrees");
  expect_vertex_limit(PolygonWall::open(wedge_vertices(kPi / 18)), 1, "10 degrees");
  expect_vertex_limit(PolygonWall::open(step_vertices(0.3)), 1, "step top");
  expect_vertex_limit(PolygonWall::open(step_vertices(0.3)), 2, "step foot");
}

// ---------------------------------------------------------------------------------------------
// Continuity: across the bisector, across the change of form at R/4, across the wall

TEST(PolygonWallContinuity, AcrossTheBisectorOfACorner) {
  for (const auto& [name, wall, b] :
       {std::tuple{"90", PolygonWall::open(wedge_vertices(kPi / 2)), unit(kPi / 4)},
        std::tuple{"270", PolygonWall::open(reflex_vertices()), unit(kPi / 4)}}) {
    const Vec2 across(-b.y(), b.x());
    for (const double r : {0.02, 0.1, 0.2, 0.35, 0.7, 0.9}) {
      double worst = 0;
      for (const double h : {1e-14, 1e-10, 1e-6, 1e-3}) {
        const double plus = gamma_at(wall, r * b + h * across);
        const double minus = gamma_at(wall, r * b - h * across);
        EXPECT_WITHIN(plus, minus, ptol::kExact) << name << " r = " << r << " h = " << h;
        worst = std::max(worst, std::abs(plus - gamma_at(wall, r * b)));
      }
      EXPECT_LE(worst, 1e-5) << name << " r = " << r;  // |grad gamma| h^2-order: symmetric
    }
  }
}

TEST(PolygonWallContinuity, WhereTheFormChangesAndThroughTheWall) {
  const PolygonWall step = PolygonWall::open(step_vertices(0.3));
  const double R = 1.0;
  // The arc form below d = R/4, chi - sum m_s above: the same function.
  for (const double x : {-0.6, 0.5, 0.9}) {
    const double y = x < 0 ? 0.25 * R : -0.3 + 0.25 * R;
    for (const double h : {1e-15, 1e-12, 1e-9}) {
      const PolygonWallFactor lo = factor(step, Vec2(x, y - h)), hi = factor(step, Vec2(x, y + h));
      EXPECT_WITHIN(hi.gamma, lo.gamma, (Tolerance{4 * kEps + 4 * h, 0})) << x << " " << h;
      EXPECT_WITHIN(hi.one_minus_gamma, lo.one_minus_gamma, (Tolerance{4 * kEps + 4 * h, 0}));
    }
  }
  // Through the wall, on a segment and at its vertices: gamma is the kernel mass in the fluid
  // everywhere, so it is continuous and differentiable across.
  for (const Vec2& p : {Vec2(-0.5, 0), Vec2(0, -0.1), Vec2(0.4, -0.3), Vec2(0, 0), Vec2(0, -0.3)}) {
    for (const Vec2& dir : {Vec2(1, 1).normalized(), Vec2(0.3, -1).normalized()}) {
      for (const double h : {1e-15, 1e-10, 1e-6}) {
        const double plus = gamma_at(step, p + h * dir), minus = gamma_at(step, p - h * dir);
        EXPECT_WITHIN(plus, minus, (Tolerance{4 * kEps + 8 * h, 0})) << p.transpose() << " " << h;
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// grad gamma against a central difference of gamma

TEST(PolygonWallGradient, MatchesACentralDifference) {
  const double h = 1e-5;
  struct Scene {
    std::string name;
    PolygonWall wall;
    std::vector<Vec2> points;
  };
  const std::vector<Scene> scenes = {
      {"90",
       PolygonWall::open(wedge_vertices(kPi / 2)),
       {{0.1, 0.2}, {0.5, 0.05}, {0.7, 0.7}, {0.03, 0.9}}},
      {"270",
       PolygonWall::open(reflex_vertices()),
       {{0.1, 0.1}, {-0.3, 0.2}, {0.2, -0.6}, {0.5, 0.5}}},
      {"10",
       PolygonWall::open(wedge_vertices(kPi / 18)),
       {0.3 * unit(0.08), 0.9 * unit(0.02), 1.5 * unit(0.1)}},
      {"step",
       PolygonWall::open(step_vertices(0.3)),
       {{0.1, -0.2}, {-0.1, 0.05}, {0.4, 0.2}, {-0.6, 0.9}}},
      {"64-gon",
       PolygonWall::closed(ngon(64, 2.0), FluidSide::inside),
       {{1.8, 0.1}, {1.2, -1.1}, {0.0, 1.05}}},
      {"obstacle",
       PolygonWall::closed(V{{0, 0}, {0, 0.4}, {0.3, 0.4}, {0.3, 0}}, FluidSide::outside),
       {{0.15, -0.1}, {-0.3, 0.2}, {0.5, 0.5}, {0.15, 0.9}}},
  };
  for (const Scene& s : scenes) {
    for (const Vec2& x : s.points) {
      ASSERT_TRUE(s.wall.contains(x)) << s.name << " " << x.transpose();
      const Vec2 g = factor(s.wall, x).grad_gamma;
      for (int k = 0; k < 2; ++k) {
        const Vec2 e = h * Vec2::Unit(k);
        const double fd = (gamma_at(s.wall, x + e) - gamma_at(s.wall, x - e)) / (2 * h);
        EXPECT_WITHIN(g[k], fd, tol::kFiniteDifference)
            << s.name << " " << x.transpose() << " " << k;
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// A circle discretised as a regular polygon

RefGeometry exact_circle(double rc) {
  return {{}, {{Vec2(0, 0), rc}}, [rc](const Vec2& y) { return y.norm() < rc; }};
}

TEST(PolygonWallCircle, CentreIsOneOnceTheApothemExceedsR) {
  for (const int n : {8, 64, 512}) {
    const PolygonWall w = PolygonWall::closed(ngon(n, 2.0), FluidSide::inside);
    const PolygonWallFactor f = factor(w, Vec2(0, 0));
    EXPECT_WITHIN(f.gamma, 1.0, ptol::kExact) << n;
    EXPECT_WITHIN(f.grad_gamma.norm(), 0.0, ptol::kExact) << n;
  }
  // Radius 1.05 R: the octagon's apothem 0.97 R reaches into the support, the 64-gon's does not.
  const PolygonWall octagon = PolygonWall::closed(ngon(8, 1.05), FluidSide::inside);
  const RefGeometry ref{ref_lines_closed(ngon(8, 1.05)), {}, [&](const Vec2& y) {
                          return octagon.signed_distance(y) > 0;
                        }};
  const double g8 = gamma_at(octagon, Vec2(0, 0));
  EXPECT_LT(g8, 1.0);
  EXPECT_WITHIN(g8, ref_gamma(ref, Vec2(0, 0), 1.0), ptol::kQuadrature);
  EXPECT_WITHIN(gamma_at(PolygonWall::closed(ngon(64, 1.05), FluidSide::inside), Vec2(0, 0)), 1.0,
                ptol::kExact);
}

TEST(PolygonWallCircle, PolygonConvergesToTheCircleAtSecondOrder) {
  const double rc = 2.0;
  for (const double delta : {0.05, 0.25, 0.5}) {
    for (const double phi : {0.0, 1.0}) {  // towards a vertex, and a generic direction
      const Vec2 x = (rc - delta) * unit(phi);
      const double circle = ref_gamma(exact_circle(rc), x, 1.0);
      std::vector<double> err;
      for (const int n : {8, 64, 512}) {
        err.push_back(
            std::abs(gamma_at(PolygonWall::closed(ngon(n, rc), FluidSide::inside), x) - circle));
      }
      const double order_coarse = std::log(err[0] / err[1]) / std::log(8.0);
      const double order_fine = std::log(err[1] / err[2]) / std::log(8.0);
      std::printf(
          "[ circle ] delta %.2f phi %.0f: |error| N=8 %.2e, 64 %.2e, 512 %.2e; orders %.3f, "
          "%.3f\n",
          delta, phi, err[0], err[1], err[2], order_coarse, order_fine);
      EXPECT_NEAR(order_fine, 2.0, kOrderTolerance) << delta << " " << phi;
      EXPECT_GT(order_coarse, 1.5) << delta << " " << phi;  // N = 8 is not yet asymptotic
    }
  }
}

TEST(PolygonWallCircle, LargeCirclesApproachThePlaneAtFirstOrder) {
  // At a fixed radius the polygon tends to the circle, not to the plane (they differ by the
  // curvature, ~1.9e-2 at radius 2R, delta = 1/4); the plane is the limit of growing radius.
  const double delta = 0.25, plane = gamma_plane_2d_c2_closed_form(delta);
  std::vector<double> diff;
  for (const double rc : {2.0, 4.0, 8.0, 16.0}) {
    const int n = static_cast<int>(256 * rc);  // polygon error ~1e-7 of the difference
    const PolygonWall w = PolygonWall::closed(ngon(n, rc), FluidSide::inside);
    diff.push_back(plane - gamma_at(w, Vec2(rc - delta, 0)));
  }
  for (std::size_t k = 0; k + 1 < diff.size(); ++k) {
    EXPECT_GT(diff[k], 0.0);
    EXPECT_NEAR(std::log2(diff[k] / diff[k + 1]), 1.0, kOrderTolerance) << k;
  }
}

// ---------------------------------------------------------------------------------------------
// Degenerate contacts with the support circle

TEST(PolygonWallDegenerate, VerticesOnTheSupportCircleAndTangentWalls) {
  // A square whose vertices lie on the support circle (up to the rounding of 1/sqrt 2).
  const double a = std::sqrt(0.5);
  const auto square = V{{-a, -a}, {a, -a}, {a, a}, {-a, a}};
  const PolygonWall inside = PolygonWall::closed(square, FluidSide::inside);
  const RefGeometry ref{ref_lines_closed(square), {}, [a](const Vec2& y) {
                          return std::abs(y.x()) < a && std::abs(y.y()) < a;
                        }};
  const double g = ref_gamma(ref, Vec2(0, 0), 1.0);
  EXPECT_WITHIN(gamma_at(inside, Vec2(0, 0)), g, ptol::kQuadrature);
  // The same square as an obstacle: the complement.
  const PolygonWall outside =
      PolygonWall::closed(V(square.rbegin(), square.rend()), FluidSide::outside);
  EXPECT_WITHIN(gamma_at(outside, Vec2(0, 0)), 1.0 - g, ptol::kQuadrature);
  // A regular 512-gon of radius exactly R about the point.
  const PolygonWall ngon_r = PolygonWall::closed(ngon(512, 1.0), FluidSide::inside);
  const RefGeometry ref512{ref_lines_closed(ngon(512, 1.0)), {}, [&](const Vec2& y) {
                             return ngon_r.signed_distance(y) > 0;
                           }};
  EXPECT_WITHIN(gamma_at(ngon_r, Vec2(0, 0)), ref_gamma(ref512, Vec2(0, 0), 1.0),
                ptol::kQuadrature);
  // A channel of width exactly 2R and a wall grazing the support by 1e-14: gamma = 1.
  const PolygonWall channel =
      PolygonWall::closed(V{{-9, -1}, {9, -1}, {9, 1}, {-9, 1}}, FluidSide::inside);
  EXPECT_WITHIN(gamma_at(channel, Vec2(0, 0)), 1.0, ptol::kExact);
  const PolygonWallFactor graze = factor(channel, Vec2(0, 1e-14));
  EXPECT_WITHIN(graze.gamma, 1.0, ptol::kExact);
  EXPECT_LT(graze.one_minus_gamma, 1e-70);  // ~(1e-14)^5.5
  EXPECT_GT(graze.one_minus_gamma, 0.0);
}

// ---------------------------------------------------------------------------------------------
// Bounds, scale and translation

TEST(PolygonWallBounds, GammaStaysInZeroOneAndComplementsItself) {
  const PolygonWall step = PolygonWall::open(step_vertices(0.3));
  double worst = 0;
  for (int i = -30; i <= 30; ++i) {
    for (int k = -30; k <= 30; ++k) {
      const Vec2 x(0.05 * i + 0.0123, 0.05 * k - 0.0077);
      const PolygonWallFactor f = factor(step, x);
      ASSERT_GE(f.gamma, 0.0);
      ASSERT_LE(f.gamma, 1.0);
      ASSERT_GE(f.one_minus_gamma, 0.0);
      worst = std::max(worst, std::abs(f.gamma + f.one_minus_gamma - 1.0));
    }
  }
  EXPECT_LE(worst, 4 * kEps);
}

TEST(PolygonWallInvariance, ScaleAndTranslation) {
  const std::vector<Vec2> base = step_vertices(0.3125);
  const std::vector<Vec2> points = {{0, 0},       {0.125, -0.0625}, {-0.25, 0.125}, {0.5, 0.3125},
                                    {0, -0.3125}, {0.0625, 0.5},    {0.75, -0.25},  {-0.625, -0.5}};
  const PolygonWall wall = PolygonWall::open(base);
  for (const double scale : {1e-6, 1e6}) {
    std::vector<Vec2> v;
    for (const Vec2& p : base) v.push_back(scale * p);
    const PolygonWall scaled = PolygonWall::open(v);
    for (const Vec2& x : points) {
      const PolygonWallFactor a = factor(wall, x), b = factor(scaled, scale * x, scale);
      EXPECT_WITHIN(b.gamma, a.gamma, ptol::kScaled) << scale << " " << x.transpose();
      EXPECT_WITHIN(b.one_minus_gamma, a.one_minus_gamma, ptol::kScaled);
      EXPECT_WITHIN(scale * b.grad_gamma.x(), a.grad_gamma.x(), ptol::kScaled);
      EXPECT_WITHIN(scale * b.grad_gamma.y(), a.grad_gamma.y(), ptol::kScaled);
    }
  }
  // Dyadic coordinates stay exact when shifted by 1e6, so any difference is the engine's.
  const Vec2 shift(1e6, -1e6);
  std::vector<Vec2> v;
  for (const Vec2& p : base) v.push_back(p + shift);
  const PolygonWall moved = PolygonWall::open(v);
  for (const Vec2& x : points) {
    const PolygonWallFactor a = factor(wall, x), b = factor(moved, x + shift);
    EXPECT_WITHIN(b.gamma, a.gamma, ptol::kScaled) << x.transpose();
    EXPECT_WITHIN(b.grad_gamma.x(), a.grad_gamma.x(), ptol::kScaled);
    EXPECT_WITHIN(b.grad_gamma.y(), a.grad_gamma.y(), ptol::kScaled);
  }
}

}  // namespace
}  // namespace sphbim::test
