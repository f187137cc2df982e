#pragma once
// The terms of the SPH-BIM gradient at any probe x near any polygonal wall in 2D (the general
// path; the plane with probes on its normal line has the faster planar path). Vectors in the
// scene frame, before division by gamma:
//   fluid:    sum_j c(phi_j, phi_i) grad_i W_ij dx^2      over lattice sites inside the fluid
//   boundary: sum_s c(phi_s, phi_i) W_is n_s w_s          n_s out of the fluid
// and their continuous references
//   fluid:    int_{fluid, |y - x| < R} c(phi(y), phi(x)) grad_x W(|x - y|) dy
//   boundary: int_{wall, |y - x| < R}  c(phi(y), phi(x)) W(|x - y|) n(y) dS
//   smoothed: int_{fluid, |y - x| < R} W(|x - y|) grad phi(y) dy        (E_smooth)
//   gamma:    int_{fluid, |y - x| < R} W(|x - y|) dy
//
// Faces: a segment of length L is cut into ceil(L / dl) equal faces (so faces meet at every
// vertex), a ray into faces of length dl from its vertex; each face carries the Gauss-Legendre
// points of FaceSpec::points_per_face.
//
// References in polar coordinates about x. The support is cut into angular sectors at the
// directions of the ends of every piece's chord in the support (vertices and crossings of the
// support circle). Inside a sector the same pieces cross the ray from x in the same order, so
// the fluid part of the ray is a fixed alternation of intervals whose ends r_s(theta) =
// -d_s / (e(theta) . n_s) are smooth: adaptive Gauss-Kronrod in theta over each sector, and in r
// over each interval, converge to the tolerance, near corners and on the wall as well.

#include <array>
#include <cstdint>
#include <vector>

#include "lattice.hpp"
#include "sphbim/field.hpp"
#include "sphbim/kernel.hpp"
#include "sphbim/polygon_wall.hpp"
#include "sphbim/scene.hpp"

namespace sphbim::detail {

/// A piece of the wall reaching into the support of a probe: its chord s in [s_lo, s_hi].
struct PieceInSupport {
  const WallPiece* piece = nullptr;
  Scalar s_lo = 0, s_hi = 0;
};

/// The pieces of `wall` whose distance to x is below R, with their chords.
void pieces_in_support(const PolygonWall& wall, const Vec2& x, Scalar R,
                       std::vector<PieceInSupport>& out);

/// A face quadrature point: position, unit normal out of the fluid, weight (a length).
struct FacePoint {
  Vec2 position = Vec2::Zero();
  Vec2 normal_out = Vec2::Zero();
  Scalar weight = 0;
};

struct GeneralFaces {
  Scalar dl = 1;
  int points_per_face = 1;
};

/// Lattice sites strictly inside the fluid with |y - x| < R (the lattice in the scene frame:
/// ((i + ox) dx, (k + oy) dx)). Only the support's columns are visited; `sites` is scratch.
/// With `indices`, also the lattice index (i, k) of each site.
using SiteIndex = std::array<std::int64_t, 2>;
void fluid_sites(const PolygonWall& wall, const std::vector<PieceInSupport>& near,
                 const LatticeGeometry& lattice, const Vec2& x, Scalar R, std::vector<Vec2>& sites,
                 std::vector<SiteIndex>* indices = nullptr);

/// The sites displaced by sigma N(0, 1) per coordinate, drawn from SiteRandom(seed,
/// realization, i, k) as on the planar path (y first, then x). A displacement that would leave
/// the fluid is redrawn: on the plane its x component only, exactly as the planar path does
/// (so the plane through either path is the same realization); at a polygon both components,
/// at most 64 times, after which the particle stays on its site. `particles` is scratch.
void displace_sites(const PolygonWall& wall, bool plane, const std::vector<Vec2>& sites,
                    const std::vector<SiteIndex>& indices, const DisorderDraw& draw,
                    std::vector<Vec2>& particles);

/// Face points of the faces that reach into the support (points outside it carry W = 0 and are
/// left out). `points` is scratch.
void face_points(const std::vector<PieceInSupport>& near, const GeneralFaces& faces, const Vec2& x,
                 Scalar R, std::vector<FacePoint>& points);

struct VectorSample {
  Vec2 value = Vec2::Zero();
  std::int64_t points = 0;  ///< particles or face points with |y - x| < R
};

VectorSample fluid_sum(const Kernel& kernel, const Field& field, Operator op,
                       const std::vector<Vec2>& sites, Scalar dx, const Vec2& x);
VectorSample boundary_sum(const Kernel& kernel, const Field& field, Operator op,
                          const std::vector<FacePoint>& points, const Vec2& x);

struct VectorReference {
  Vec2 value = Vec2::Zero();
  Scalar error_estimate = 0;  ///< max-norm estimate of the absolute error
};

VectorReference fluid_reference(const Kernel& kernel, const Field& field, Operator op,
                                const PolygonWall& wall, const std::vector<PieceInSupport>& near,
                                const Vec2& x);
VectorReference boundary_reference(const Kernel& kernel, const Field& field, Operator op,
                                   const std::vector<PieceInSupport>& near, const Vec2& x);
VectorReference smoothed_reference(const Kernel& kernel, const Field& field,
                                   const PolygonWall& wall,
                                   const std::vector<PieceInSupport>& near, const Vec2& x);

/// gamma by the polar quadrature, for any kernel (the closed forms are used where they exist:
/// see wall_factor_at).
Scalar gamma_by_quadrature(const Kernel& kernel, const PolygonWall& wall,
                           const std::vector<PieceInSupport>& near, const Vec2& x);

/// The largest k . y over the fluid in the support of x: the bound of an exponential field's
/// exponent that the sums and references reach.
Scalar max_linear_over_fluid_support(const PolygonWall& wall,
                                     const std::vector<PieceInSupport>& near, const Vec2& x,
                                     Scalar R, const Vec2& k);

/// gamma at x: the plane's closed form for a planar wall, the per-segment closed form for
/// Wendland C2 (polygon_wall_factor), the polar quadrature otherwise.
Scalar wall_factor_at(const Scene& scene, const Kernel& kernel, const PolygonWall& wall,
                      const std::vector<PieceInSupport>& near, const Vec2& x);

}  // namespace sphbim::detail
