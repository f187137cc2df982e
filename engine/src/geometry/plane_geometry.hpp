#pragma once
// The plane x = 0 with the fluid in x > 0, in 2D and 3D: the simplest geometry of the pipeline.
// A lattice line in the fluid is wholly fluid, the faces are the paper's (2D: centres at
// (0, (k + offset) w); 3D: squares of side w centred at (0, (k + offset) w, (m + offset) w)), gamma
// is in closed form, and the section about a probe is the wall line of the plane through the
// probe's normal (in 3D the meridian half plane, axial).

#include "geometry/faces.hpp"
#include "geometry/wall_geometry.hpp"

namespace sphbim::detail {

class PlaneGeometry final : public WallGeometry {
 public:
  explicit PlaneGeometry(int dimension) : dimension_(dimension) {}

  void visit_site_runs(const Lattice& lattice, std::span<const Ball> balls,
                       RunSink sink) const override;
  void face_points(const FaceLayout& faces, const Vec3& x, FaceSink sink) const override;
  void face_lines(const FaceLayout& faces, const Vec3& x,
                  std::vector<FaceLine>& out) const override;
  Scalar face_points_bound(Scalar w, int points_per_face, const Vec3& x) const override;
  WallFactorAt wall_factor(const Kernel& unit_kernel, const Vec3& x) const override;
  void references(const Kernel& unit_kernel, std::span<const Field> unit_fields, Operator op,
                  const Vec3& x, ReferenceRequest request, Scalar gamma,
                  std::span<ReferenceSet> out) const override;
  /// The section about x on which the references are computed (x in the fluid or on the wall).
  void section(const Vec3& x, Section& out) const;
  bool contains(const Vec3& p) const override { return p.x() > 0.0; }
  Scalar signed_distance(const Vec3& p) const override { return p.x(); }
  bool is_half_space() const override { return true; }
  Scalar max_linear_in_ball(const Vec3& x, const Vec3& k, Scalar radius) const override;

 private:
  /// The runs of one ball (a sum's support): the plane's simplest case, without the union.
  void support_runs(const Lattice& lattice, const Ball& ball, RunSink sink) const;

  int dimension_;
  mutable std::vector<SiteRun> runs_;
  mutable std::vector<std::int64_t> wanted_, allowed_;
  mutable std::vector<FacePoint> chunk_;
  mutable std::vector<FaceLine> lines_;
};

}  // namespace sphbim::detail
