// The discretized scene about a probe (sphbim/discretization.hpp) against the evaluator: the
// particles drawn are as many as the probe's fluid sum visited (Cost::particles), the face points
// in the support as many as its boundary sum (Cost::faces), for the plane and polygons in 2D and
// the plane and a mesh in 3D, ordered and disordered; every 2D face's weights sum to its length,
// and a 3D wall's face points lie on it; the particles lie in the fluid and the support; and the
// refusals name their key.

#include "sphbim/discretization.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "mesh_support.hpp"
#include "sphbim/evaluator.hpp"
#include "sphbim/verification/scenes.hpp"
#include "tolerance.hpp"

namespace sphbim {
namespace {

namespace v = verification;

/// The paper's Fig. 1: R/dx = 3, R/dl = 1.5, disorder delta = 0.05 R, probes every R/10 on
/// the normal segment of length R.
Scene fig1_scene() {
  Scene s;
  s.particles.R_over_dx = 3;
  s.faces.R_over_dl = 1.5;
  s.particles.disorder.sigma = 0.05;
  s.probes = NormalProbes{{0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0}};
  return s;
}

struct Case {
  std::string name;
  Scene scene;
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.name;
}

std::vector<Case> cases() {
  std::vector<Case> out;
  out.push_back({"fig1", fig1_scene()});
  Scene plane = fig1_scene();
  plane.particles.disorder.sigma = 0;
  plane.particles.R_over_dx = 7.3;
  plane.particles.offset = Vec3(0.25, 0.4, 0);
  plane.faces.R_over_dl = 3.7;
  plane.faces.offset = 0.3;
  plane.faces.points_per_face = 3;
  plane.kernel.R = 2.5;
  out.push_back({"plane_ordered", plane});
  Scene wedge = v::polygon_scene(v::wedge(40), {Vec2(0.6, 0.1), Vec2(0.3, 0.2), Vec2(1.5, 0.9)});
  wedge.particles.R_over_dx = 9;
  wedge.faces.R_over_dl = 5;
  wedge.faces.points_per_face = 2;
  out.push_back({"wedge_ordered", wedge});
  Scene step = v::polygon_scene(v::step(), {Vec2(0.1, 0.05), Vec2(0.3, -0.4), Vec2(0, 0)});
  step.particles.R_over_dx = 6;
  step.particles.disorder = {0.08, SigmaRelativeTo::R, 7, 1};
  step.faces.R_over_dl = 2.5;
  out.push_back({"step_disordered", step});
  Scene cylinder = v::polygon_scene(v::cylinder(0.7, 9), {Vec2(1.0, 0.2), Vec2(0.0, 0.75)}, true,
                                    FluidSide::outside);
  cylinder.particles.R_over_dx = 5;
  cylinder.particles.disorder = {0.3, SigmaRelativeTo::dx, 3, 1};
  cylinder.faces.R_over_dl = 6;
  cylinder.faces.points_per_face = 4;
  out.push_back({"cylinder_disordered", cylinder});
  Scene plane3d;
  plane3d.dimension = 3;
  plane3d.kernel.R = 1.5;
  plane3d.particles.R_over_dx = 5;
  plane3d.particles.offset = Vec3(0.5, 0.25, 0.1);
  plane3d.faces.R_over_dl = 3;
  plane3d.faces.offset = 0.2;
  plane3d.faces.points_per_face = 2;
  plane3d.probes = NormalProbes{{0.0, 0.3}};
  out.push_back({"plane3d_ordered", plane3d});
  Scene box = test::box_scene(4.0, {Vec3(0, 0, 2), Vec3(0.5, 0.5, 0.5), Vec3(2, 2, 2)});
  box.particles.R_over_dx = 4;
  box.faces.R_over_dl = 2;
  box.faces.points_per_face = 2;
  out.push_back({"box_ordered", box});
  box.particles.disorder = {0.05, SigmaRelativeTo::R, 3, 1};
  out.push_back({"box_disordered", box});
  return out;
}

/// The cases of one dimension.
std::vector<Case> cases_in(int dimension) {
  std::vector<Case> out;
  for (const Case& c : cases())
    if (c.scene.dimension == dimension) out.push_back(c);
  return out;
}

class Discretization : public ::testing::TestWithParam<Case> {};
class Discretization2d : public Discretization {};
class Discretization3d : public Discretization {};

// One realization: the counts are the evaluator's, probe by probe, exactly.
TEST_P(Discretization, CountsAreTheEvaluatorsForEveryProbe) {
  const Scene& s = GetParam().scene;
  const SceneResult result = evaluate(s);
  ASSERT_EQ(result.probes.size(), probe_count(s));
  for (std::size_t p = 0; p < result.probes.size(); ++p) {
    SCOPED_TRACE("probe " + std::to_string(p));
    const SceneDiscretization d = discretize(s, p, 0);
    EXPECT_GT(d.particles.size(), 0u);
    EXPECT_EQ(static_cast<std::int64_t>(d.particles.size()), result.probes[p].cost.particles);
    EXPECT_EQ(d.face_points_in_support(), result.probes[p].cost.faces);
  }
}

// Several realizations: the engine reports the mean count over them, which the drawn
// realizations reproduce to its rounding.
TEST_P(Discretization, RealizationsAverageToTheEvaluatorsCount) {
  Scene s = GetParam().scene;
  if (s.particles.disorder.sigma == 0) GTEST_SKIP() << "ordered: one realization";
  constexpr int kRealizations = 6;
  s.particles.disorder.realizations = kRealizations;
  const SceneResult result = evaluate(s);
  for (std::size_t p = 0; p < result.probes.size(); ++p) {
    double sum = 0;
    bool differ = false;
    std::size_t first = 0;
    for (int r = 0; r < kRealizations; ++r) {
      const SceneDiscretization d = discretize(s, p, r);
      EXPECT_EQ(d.realization, r);
      EXPECT_EQ(d.realizations, kRealizations);
      sum += static_cast<double>(d.particles.size());
      if (r == 0) first = d.particles.size();
      differ = differ || d.particles != discretize(s, p, 0).particles;
    }
    EXPECT_LE(std::abs(sum / kRealizations - static_cast<double>(result.probes[p].cost.particles)),
              0.5)
        << "probe " << p << ", first realization " << first;
    EXPECT_TRUE(differ) << "the realizations drew the same particles";
  }
}

TEST_P(Discretization, ParticlesLieInTheFluidAndTheSupport) {
  const Scene& s = GetParam().scene;
  for (std::size_t p = 0; p < probe_count(s); ++p) {
    const SceneDiscretization d = discretize(s, p, 0);
    ASSERT_EQ(d.probes.size(), probe_count(s));
    const Vec3 x = d.probes[p];
    for (const Vec3& q : d.particles) {
      EXPECT_LT((q - x).norm(), s.kernel.R * (1 + 1e-15));
      if (std::holds_alternative<PlaneWall>(s.wall)) {
        EXPECT_GT(q.x(), 0.0);
      }
      if (s.dimension == 2) {
        EXPECT_EQ(q.z(), 0.0);
      }
      if (std::holds_alternative<MeshSpec>(s.wall)) {  // the box [0, 4]^3, fluid inside
        EXPECT_TRUE((q.array() > 0.0).all() && (q.array() < 4.0).all()) << q.transpose();
      }
    }
  }
}

// Each face's Gauss weights sum to its length, the faces of a line tile it without gap, and a
// point is in the support exactly when it lies within R of the probe.
TEST_P(Discretization2d, FacesAndTheirWeights) {
  const Scene& s = GetParam().scene;
  const SceneDiscretization d = discretize(s, 0, 0);
  ASSERT_FALSE(d.faces.empty());
  std::vector<double> weight(d.faces.size(), 0.0);
  std::vector<int> points(d.faces.size(), 0);
  for (const FaceQuadraturePoint& q : d.face_points) {
    ASSERT_LT(q.face, d.faces.size());
    weight[q.face] += q.weight;
    ++points[q.face];
    const double r = (q.position - d.probes[0]).norm() / s.kernel.R;
    if (std::abs(r - 1) > 1e-12) {
      EXPECT_EQ(q.in_support, r < 1) << "r/R = " << r;
    }
    EXPECT_TRUE(test::within(q.normal_out.norm(), 1.0, test::tol::kRoundOff));
  }
  double total_weight = 0, total_length = 0;
  for (std::size_t f = 0; f < d.faces.size(); ++f) {
    const double length = (d.faces[f].end - d.faces[f].start).norm();
    EXPECT_EQ(points[f], s.faces.points_per_face);
    EXPECT_TRUE(test::within(weight[f], length, test::tol::kRoundOff)) << "face " << f;
    total_weight += weight[f];
    total_length += length;
  }
  EXPECT_TRUE(test::within(total_weight, total_length, test::tol::kRoundOff));
  // The plane's faces have length dl, centred at (0, (k + offset) dl).
  if (std::holds_alternative<PlaneWall>(s.wall)) {
    const double dl = s.kernel.R / s.faces.R_over_dl;
    for (const DiscreteFace& f : d.faces) {
      EXPECT_TRUE(test::within((f.end - f.start).norm(), dl, test::tol::kRoundOff));
      const double k = 0.5 * (f.start.y() + f.end.y()) / dl - s.faces.offset;
      EXPECT_TRUE(test::within(k, std::round(k), {1e-12, 0}));
      EXPECT_EQ(f.normal_out, Vec2(-1, 0));
    }
  }
}

// A 3D wall's face points are those in the support, on the wall (the plane x = 0, or a face of
// the box [0, 4]^3) with its unit normal out of the fluid and a positive area; the wall's
// triangles are the mesh's, or the plane's square of side 2R about the probe.
TEST_P(Discretization3d, FacePointsLieOnTheWall) {
  const Scene& s = GetParam().scene;
  std::size_t points = 0;  // a probe far from the wall has none
  for (std::size_t p = 0; p < probe_count(s); ++p) {
    const SceneDiscretization d = discretize(s, p, 0);
    EXPECT_EQ(d.dimension, 3);
    EXPECT_TRUE(d.faces.empty());
    points += d.face_points.size();
    for (const FaceQuadraturePoint& q : d.face_points) {
      EXPECT_TRUE(q.in_support);
      EXPECT_LT((q.position - d.probes[p]).norm(), s.kernel.R);
      EXPECT_GT(q.weight, 0.0);
      if (const auto* mesh = std::get_if<MeshSpec>(&s.wall)) {
        // On the face whose outward normal it carries: the coordinate of that axis at 0 or 4.
        int axis = 0;
        q.normal_out.cwiseAbs().maxCoeff(&axis);
        EXPECT_TRUE(test::within(q.normal_out.cwiseAbs()[axis], 1.0, test::tol::kRoundOff));
        const double side = q.normal_out[axis] > 0 ? 4.0 : 0.0;
        EXPECT_TRUE(test::within(q.position[axis], side, {1e-14, 0})) << q.position.transpose();
        EXPECT_EQ(d.surface.triangles, mesh->triangles);
      } else {
        EXPECT_EQ(q.normal_out, Vec3(-1, 0, 0));
        EXPECT_EQ(q.position.x(), 0.0);
        ASSERT_EQ(d.surface.vertices.size(), 4u);
        for (const Vec3& v : d.surface.vertices)
          EXPECT_TRUE(test::within((v - d.probes[p]).tail<2>().cwiseAbs().maxCoeff(), s.kernel.R,
                                   test::tol::kRoundOff));
      }
    }
  }
  EXPECT_GT(points, 0u);
}

INSTANTIATE_TEST_SUITE_P(Scenes, Discretization, ::testing::ValuesIn(cases()),
                         [](const auto& param_info) { return param_info.param.name; });
INSTANTIATE_TEST_SUITE_P(Scenes, Discretization2d, ::testing::ValuesIn(cases_in(2)),
                         [](const auto& param_info) { return param_info.param.name; });
INSTANTIATE_TEST_SUITE_P(Scenes, Discretization3d, ::testing::ValuesIn(cases_in(3)),
                         [](const auto& param_info) { return param_info.param.name; });

// The paper's Fig. 1 configuration at the wall, counted by hand: an ordered lattice at
// ((i + 1/2) dx, k dx), dx = R/3, has 13 sites with x > 0 strictly inside the unit half disc;
// the faces of length R/1.5 centred at (0, k dl) reaching into the chord [-R, R] are k = -2..2.
TEST(DiscretizationFig1, TheWallProbe) {
  Scene s = fig1_scene();
  s.particles.disorder.sigma = 0;
  const SceneDiscretization d = discretize(s, 0, 0);
  int sites = 0;
  for (int i = 0; i < 3; ++i)
    for (int k = -3; k <= 3; ++k) sites += std::hypot((i + 0.5) / 3, k / 3.0) < 1;
  EXPECT_EQ(static_cast<int>(d.particles.size()), sites);
  EXPECT_EQ(sites, 13);
  EXPECT_EQ(d.faces.size(), 5u);
  EXPECT_EQ(d.face_points_in_support(), 3);  // centres at 0 and +-2/3; +-4/3 lie outside
  EXPECT_EQ(d.probes.size(), 11u);
  EXPECT_EQ(d.wall.vertices.size(), 2u);
  EXPECT_FALSE(d.wall.closed);
}

TEST(DiscretizationRefusals, NameTheirKey) {
  const Scene s = fig1_scene();
  auto key_of = [](auto&& f) -> std::string {
    try {
      f();
    } catch (const InvalidScene& e) {
      return e.key();
    }
    return "(no refusal)";
  };
  EXPECT_EQ(key_of([&] { discretize(s, 11, 0); }), "probe");
  EXPECT_EQ(key_of([&] { discretize(s, 0, 1); }), "realization");
  EXPECT_EQ(key_of([&] { discretize(s, 0, -1); }), "realization");
  Scene ordered = s;
  ordered.particles.disorder.sigma = 0;
  ordered.particles.disorder.realizations = 5;
  EXPECT_EQ(key_of([&] { discretize(ordered, 0, 1); }), "realization");
  Scene bad = s;
  bad.particles.R_over_dx = -1;
  EXPECT_EQ(key_of([&] { discretize(bad, 0, 0); }), "particles.R_over_dx");
  Limits tight;
  tight.max_particles = 10;
  EXPECT_EQ(key_of([&] { discretize(s, 0, 0, tight); }), "particles.R_over_dx");
}

}  // namespace
}  // namespace sphbim
