#pragma once
// A scene of the paper's kind, as plain typed values. Lengths are absolute; the kernel support
// radius R sets the scale and every discretisation is given relative to it (R/dx, R/dl, d/R).
// The wall, the probes and the quantity are variants: each alternative carries exactly the
// values it needs. Parsing (JSON, defaults, unknown keys) happens at the edge, in server/io;
// `validate` here checks the values themselves and names the offending key.

#include <cstdint>
#include <variant>
#include <vector>

#include "sphbim/field.hpp"
#include "sphbim/kernel.hpp"
#include "sphbim/mesh_wall.hpp"
#include "sphbim/polygon_wall.hpp"
#include "sphbim/types.hpp"

namespace sphbim {

/// The infinite plane x = 0 with the fluid in x > 0, in 2D and 3D (the paper's wall).
struct PlaneWall {
  bool operator==(const PlaneWall&) const = default;
};

/// A polygonal wall in 2D (conventions in polygon_wall.hpp): the fluid lies on the left of
/// every segment; `fluid` is checked against the orientation of a closed wall.
struct PolygonSpec {
  std::vector<Vec2> vertices;
  bool closed = false;
  FluidSide fluid = FluidSide::inside;  ///< closed walls only
  bool operator==(const PolygonSpec&) const = default;
};

/// The wall: the plane (2D, 3D), a polygon (2D) or a closed triangle mesh (3D, mesh_wall.hpp).
using WallSpec = std::variant<PlaneWall, PolygonSpec, MeshSpec>;

/// Probes on the plane's normal line at (d, 0[, 0]), d = d_over_R R, each d/R in [0, 1]: the
/// paper's probes.
struct NormalProbes {
  std::vector<Scalar> d_over_R = {0.0};
};

/// Probes anywhere in the fluid or on the wall (2D): absolute positions in the scene frame,
/// the z component 0.
struct PointProbes {
  std::vector<Vec3> points;
};

using ProbeSpec = std::variant<NormalProbes, PointProbes>;

/// The gradient of a scalar field, reported as its component along `direction` (a unit
/// vector; the paper's e_x, the plane's normal into the fluid, by default). The full vectors
/// are reported too.
struct Gradient {
  Field field = AffineField{};
  Vec3 direction = Vec3::UnitX();
};

/// A vector field u = (u_x, u_y[, u_z]), each component one of the scalar fields; u_z is a 3D
/// scene's only.
struct VectorField {
  Field x = AffineField{};
  Field y = AffineField{0.0, Vec3Param(0.0, 1.0, 0.0)};
  Field z = AffineField{0.0, Vec3Param(0.0, 0.0, 1.0)};
};

/// The divergence du_x/dx + du_y/dy (+ du_z/dz in 3D) of a vector field, the paper's stated next
/// step.
struct Divergence {
  VectorField field;
};

/// What the SPH-BIM operator approximates.
using Quantity = std::variant<Gradient, Divergence>;

/// How the SPH-BIM gradient combines phi_i with the neighbours' values.
///   plain      (paper eqs. 6-7): sum phi_j grad W_ij w_j + sum phi_s W_is n_s w_s
///   difference: (phi_j - phi_i) and (phi_s - phi_i)   exactly zero on a constant field
///   symmetric:  (phi_j + phi_i) and (phi_s + phi_i)
enum class Operator { plain, difference, symmetric };

enum class SigmaRelativeTo { R, dx };

struct KernelSpec {
  KernelType type = KernelType::wendland_c2;
  Scalar R = 1.0;  ///< support radius
};

struct DisorderSpec {
  Scalar sigma = 0.0;  ///< standard deviation of the displacement, per coordinate
  SigmaRelativeTo relative_to = SigmaRelativeTo::R;
  std::uint64_t seed = 1;
  int realizations = 1;  ///< evaluated once when sigma = 0, however many are asked
};

struct ParticleSpec {
  Scalar R_over_dx = 4.0;
  /// Lattice sites at ((i + offset.x) dx, (k + offset.y) dx[, (m + offset.z) dx]) in the scene
  /// frame (the plane's wall at x = 0, its probe line y = 0[, z = 0]); a 2D scene uses the first
  /// two components. (1/2, 0, 0) reproduces the paper's Table I.
  Vec3 offset = Vec3(0.5, 0.0, 0.0);
  DisorderSpec disorder;
};

struct FaceSpec {
  Scalar R_over_dl = 4.0;
  /// The plane's face centres at (0, (k + offset) dl) in 2D; in 3D square faces of side dl
  /// centred at (0, (k + offset) dl, (m + offset) dl). 0 puts the probe line on a face centre.
  /// A polygon's faces tile each segment from its vertices: 0 there.
  Scalar offset = 0.0;
  /// Gauss-Legendre points per face (per direction in 3D: k x k points on a square face); 1 is
  /// the paper's face-centre rule.
  int points_per_face = 1;
};

/// Which results a request needs; the work done follows from it.
struct OutputSet {
  bool terms = true;  ///< fluid and boundary terms, exact and discrete
  bool E_dx = true;
  bool E_dl = true;
  bool E_discr = true;
  bool E_smooth = true;

  bool needs_fluid_discrete() const { return terms || E_dx || E_discr; }
  bool needs_boundary_discrete() const { return terms || E_dl || E_discr; }
  bool needs_fluid_exact() const { return terms || E_dx || E_discr; }
  bool needs_boundary_exact() const { return terms || E_dl || E_discr; }
};

struct Scene {
  /// 2, or 3 for the planar wall: a cubic lattice, square faces, the 3D kernels and gamma.
  int dimension = 2;
  KernelSpec kernel;
  WallSpec wall = PlaneWall{};
  Quantity quantity = Gradient{};
  ParticleSpec particles;
  FaceSpec faces;
  Operator op = Operator::plain;
  ProbeSpec probes = NormalProbes{};
  /// Position of the whole scene along the wall (wall, probes, lattice, faces and field move
  /// together). Every quantity is computed relative to the probe and the field is given in
  /// the scene frame, so no coordinate of size origin is ever formed: a translated scene gives
  /// the same numbers, and reuses the same cached terms.
  Scalar origin_along_wall = 0.0;
  OutputSet outputs;
};

/// Guards against scenes that would exhaust memory or time.
struct Limits {
  /// Particles generated per probe and realization. The default keeps the disordered
  /// particle buffer well under 2.4 GiB.
  std::int64_t max_particles = 100'000'000;
  std::int64_t max_faces = 100'000'000;
  int max_realizations = 1'000'000;
};

/// Largest |k| R of a sine field: the references resolve every oscillation in the support, at a
/// cost growing like (kR)^2 (about 0.1 s per probe at kR = 100).
inline constexpr Scalar kMaxOscillationKR = 1000;
/// Largest |k| R of an exponential field: the references grade their panels down to a layer's
/// thickness 1 / |k|, and reach their tolerance up to |k| R of about 2e4 (measured on the plane);
/// a thinner layer is finer than any lattice the particle cap allows.
inline constexpr Scalar kMaxLayerKR = 1e4;
/// Largest |k| R of an exponential field on a mesh wall. In 3D the particle cap allows at most
/// about R / dx = 290 in a support, so a layer thinner than R / 200 is unresolved by every
/// lattice; and the mesh's adaptive cones grow costly beyond (measured: a layer growing along an
/// edge's faces takes 0.4 s a reference at |k| R = 200, minutes at 1000).
inline constexpr Scalar kMaxMeshLayerKR = 200;
/// Largest |phi| accepted where the sums and references reach (the supports of the probes):
/// beyond it, phi times the kernel and its gradient could overflow to infinity.
inline constexpr Scalar kMaxFieldMagnitude = 1e250;
/// Largest terms the engine represents: |phi| / R, the size of every gradient term.
inline constexpr Scalar kMaxTermMagnitude = 1e300;

/// Largest |coordinate| / R of a polygon vertex or a probe point.
inline constexpr Scalar kMaxCoordinateOverR = 1e8;

/// Throws InvalidScene naming the key of the first bad value: non-finite numbers, zero or
/// negative spacings, probes outside the fluid, an unsupported combination (a polygon wall,
/// point probes or a divergence in 3D), a bad polygon, a particle or face count above the cap,
/// a field that overflows within the supports (|phi| > kMaxFieldMagnitude, or terms
/// |phi| / R > kMaxTermMagnitude) or oscillates faster than the references resolve
/// (|k| R > kMaxOscillationKR).
void validate(const Scene& scene, const Limits& limits = {});

/// Lattice sites strictly inside the fluid and the kernel support of the probe at (d, 0[, 0])
/// (a plane scene), or of the given point: what an ordered fluid sum visits.
std::int64_t particles_in_support(const Scene& scene, Scalar d_over_R);

const char* to_string(Operator op);
const char* to_string(SigmaRelativeTo r);

}  // namespace sphbim
