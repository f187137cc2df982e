#pragma once
// A wall as the evaluation pipeline sees it. Every wall (the plane in 2D and 3D, a polygon in
// 2D) is a WallGeometry that gives the pipeline what it needs, in units of R in the scene frame:
//   - the lattice sites strictly inside the fluid and a union of balls, as runs for SIMD lanes;
//   - the face quadrature points with their normals and weights;
//   - gamma and grad gamma at a probe;
//   - the continuous references at a probe: the plane and a polygon give the 2D section about
//     it on which the one polar integrator computes them, a mesh its own cone quadrature;
//   - whether a point is in the fluid, and which components a disordered particle redraws.
// The pipeline calls a geometry once per sum, never per particle: the virtual calls stay out of
// the loops.

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "geometry/lattice.hpp"
#include "pipeline/function_ref.hpp"
#include "sphbim/kernel.hpp"
#include "sphbim/polygon_wall.hpp"
#include "sphbim/scene.hpp"

namespace sphbim::detail {

/// A face quadrature point: its position, the unit normal out of the fluid, and its weight (a
/// length in 2D, an area in 3D), all in units of R.
struct FacePoint {
  Vec3 position = Vec3::Zero();
  Vec3 normal_out = Vec3::Zero();
  Scalar weight = 0;
};

/// The faces of a scene in units of R: side w = dl / R, the plane's offset, the points per face
/// and their Gauss-Legendre rule on [-1, 1] (a mesh picks its triangle rule from the count).
struct FaceLayout {
  Scalar w = 0.25;
  Scalar offset = 0;
  int points_per_face = 1;
  std::vector<Scalar> nodes, weights;
};

using FaceSink = FunctionRef<void(std::span<const FacePoint>)>;

struct FaceLine;  // geometry/faces.hpp

struct WallFactorAt {
  Scalar gamma = 1;
  Scalar one_minus_gamma = 0;      ///< accurate in relative terms as the wall leaves the support
  Vec3 grad_gamma = Vec3::Zero();  ///< in units of 1/R
};

/// A straight piece of a wall's 2D section reaching into the unit support of a probe: the
/// points origin + s tangent for s in [s_lo, s_hi] (its chord in the support), its unit normal
/// into the fluid.
struct SectionPiece {
  Vec2 origin = Vec2::Zero();
  Vec2 tangent = Vec2::UnitY();
  Vec2 normal = Vec2::UnitX();
  Scalar s_lo = 0, s_hi = 0;
};

struct ReferenceValue {
  Vec3 value = Vec3::Zero();
  Scalar error_estimate = 0;  ///< absolute, max norm
};

struct ReferenceRequest {
  bool fluid = false, boundary = false, smoothed = false;
};

struct ReferenceSet {
  std::optional<ReferenceValue> fluid, boundary, smoothed;
};

class WallGeometry;

/// The wall about a probe x as the one polar integrator sees it: a 2D section through x whose
/// pieces reach into the unit disc about x. In 3D the plane's section is the meridian half
/// plane of the normal through the probe (axial: the integrals carry the weight pi |s|).
struct Section {
  Vec2 x = Vec2::Zero();
  std::vector<SectionPiece> pieces;
  bool on_wall = false;  ///< x lies on the wall: each sector's side is asked at a point of it
  bool axial = false;
  const WallGeometry* geometry = nullptr;  ///< for the side of a sector: contains()
};

class WallGeometry {
 public:
  virtual ~WallGeometry() = default;

  /// Runs of the lattice sites strictly inside the fluid and the union of `balls`, line by line
  /// in increasing (i, k), handed to `sink` in chunks.
  virtual void visit_site_runs(const Lattice& lattice, std::span<const Ball> balls,
                               RunSink sink) const = 0;
  /// The same runs, collected.
  void site_runs(const Lattice& lattice, std::span<const Ball> balls,
                 std::vector<SiteRun>& runs) const {
    runs.clear();
    visit_site_runs(lattice, balls, [&](std::span<const SiteRun> chunk) {
      runs.insert(runs.end(), chunk.begin(), chunk.end());
    });
  }
  /// The face points strictly inside the unit support of x, handed to `sink` in chunks.
  virtual void face_points(const FaceLayout& faces, const Vec3& x, FaceSink sink) const = 0;
  /// A 2D wall's lines of faces reaching into the unit support of x, each with its chord there:
  /// its face_points are theirs. A 3D wall has none (`out` empty).
  virtual void face_lines(const FaceLayout& faces, const Vec3& x,
                          std::vector<FaceLine>& out) const = 0;
  /// Upper bound of the face points in the support of the probe x (refused above the limit),
  /// for faces of side w = dl / R and the scene's points per face; InvalidScene naming
  /// faces.R_over_dl when the faces could not even be laid out.
  virtual Scalar face_points_bound(Scalar w, int points_per_face, const Vec3& x) const = 0;
  virtual WallFactorAt wall_factor(const Kernel& unit_kernel, const Vec3& x) const = 0;
  /// The requested references (numerics/references.hpp defines them) of each field at x, in
  /// the fluid or on the wall, into out[c]; `gamma` is the wall factor at x.
  virtual void references(const Kernel& unit_kernel, std::span<const Field> unit_fields,
                          Operator op, const Vec3& x, ReferenceRequest request, Scalar gamma,
                          std::span<ReferenceSet> out) const = 0;
  /// Strictly inside the fluid.
  virtual bool contains(const Vec3& p) const = 0;
  /// The distance to the wall, positive in the fluid.
  virtual Scalar signed_distance(const Vec3& p) const = 0;
  /// Whether the fluid is x > 0 and nothing else: a displaced particle outside it redraws its x
  /// component only (the others cannot take it back into the fluid).
  virtual bool is_half_space() const = 0;
  /// The largest k . y over the fluid within `radius` of x: the bound of an exponential field's
  /// exponent that the sums and references reach.
  virtual Scalar max_linear_in_ball(const Vec3& x, const Vec3& k, Scalar radius) const = 0;
};

/// The geometry of a scene's wall in units of R, validated (InvalidScene keys under "wall").
/// `plane_as_polygon` evaluates a 2D plane through the polygon geometry (EvaluatorOptions).
std::unique_ptr<WallGeometry> make_geometry(const Scene& scene, bool plane_as_polygon);

/// The face layout of a scene in units of R, into `layout` (its Gauss rule recomputed only when
/// the points per face change).
void update_face_layout(const Scene& scene, FaceLayout& layout);

/// The lattice of a scene in units of R.
inline Lattice lattice_of(const Scene& s) {
  return {1.0 / s.particles.R_over_dx, s.particles.offset, s.dimension};
}

}  // namespace sphbim::detail
