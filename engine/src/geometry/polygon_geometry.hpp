#pragma once
// A polygonal wall in 2D (polygon_wall.hpp), in units of R. A lattice column is split by its
// crossings with the wall into intervals wholly in or out of the fluid; a segment of length L is
// cut into ceil(L / w) equal faces that meet at its vertices, a ray into faces of w from its
// vertex; gamma is the per-segment closed form for Wendland C2 and the polar quadrature
// otherwise; the section about a probe is the pieces reaching into its support.

#include <optional>

#include "geometry/faces.hpp"
#include "geometry/wall_geometry.hpp"

namespace sphbim::detail {

class PolygonGeometry final : public WallGeometry {
 public:
  /// `wall` in units of R.
  explicit PolygonGeometry(PolygonWall wall) : wall_(std::move(wall)) {}
  /// The plane x = 0 as a polygon: one segment and two rays for the lattice and the
  /// references, the plane's own faces (one line with centres at (0, (k + offset) w)).
  static PolygonGeometry plane();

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
  bool contains(const Vec3& p) const override { return wall_.contains(Vec2(p.x(), p.y())); }
  Scalar signed_distance(const Vec3& p) const override {
    return wall_.signed_distance(Vec2(p.x(), p.y()));
  }
  bool is_half_space() const override { return plane_faces_; }
  Scalar max_linear_in_ball(const Vec3& x, const Vec3& k, Scalar radius) const override;

  const PolygonWall& wall() const { return wall_; }

 private:
  /// A piece reaching within `radius` of a point: its chord s in [s_lo, s_hi] there.
  struct NearPiece {
    const WallPiece* piece = nullptr;
    Scalar s_lo = 0, s_hi = 0;
  };
  void pieces_near(const Vec2& x, Scalar radius, std::vector<NearPiece>& out) const;
  /// The fluid's index intervals of the column at X whose y lies in [lo, hi].
  void column_intervals(const Lattice& lattice, Scalar X, Scalar lo, Scalar hi,
                        const std::vector<NearPiece>& crossing,
                        std::vector<std::int64_t>& intervals) const;

  PolygonWall wall_;
  bool plane_faces_ = false;  ///< the plane as a polygon: its faces are the plane's
  mutable std::vector<NearPiece> near_;
  mutable std::vector<Scalar> cuts_;
  mutable std::vector<SiteRun> runs_;
  mutable std::vector<std::int64_t> wanted_, allowed_;
  mutable std::vector<FacePoint> chunk_;
  mutable std::vector<FaceLine> lines_;
};

}  // namespace sphbim::detail
