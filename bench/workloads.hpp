#pragma once
// The three workloads of bench/numpy_reference.py, on the engine, and a 3D one it lacks.

#include <string>
#include <vector>

#include "sphbim/types.hpp"

namespace sphbim::bench {

/// map: E_discr at the wall for R/dx in linspace(2, 10, 81) x R/dl in linspace(1, 10, 91).
struct MapResult {
  int points = 0;
  Scalar checksum = 0;                            ///< sum of |E_discr|
  Scalar F = 0, B = 0;                            ///< continuous terms at the wall
  long long fluid_terms = 0, boundary_terms = 0;  ///< discrete terms actually computed
};
MapResult run_map();

/// The map's points through the polygon geometry: the plane as a polygon (the same numbers as
/// run_map, through the general geometry), or the corner of the fluid quadrant x > 0, y > 0
/// with the probe at the corner. No NumPy counterpart.
enum class MapWall { plane_as_polygon, corner };
MapResult run_map_polygon(MapWall wall);

/// disorder: mean |eps_dx| over 200 realizations and 11 probes, for R/dx x sigma/R.
struct DisorderRow {
  Scalar R_over_dx = 0, sigma = 0;
  Scalar mean_abs_error = 0;
  /// Standard error of mean_abs_error, bounded as if the 11 probes of a realization were
  /// fully correlated (they share the particles).
  Scalar standard_error = 0;
};
std::vector<DisorderRow> run_disorder();

/// highres: R/dx = 2048 at d/R = 0 and 0.5, the discrete fluid term and its error.
struct HighresProbe {
  Scalar d_over_R = 0;
  Scalar discrete = 0, exact = 0;
  Scalar error = 0;  ///< discrete - exact, as the reference prints it
  long long particles = 0;
};
std::vector<HighresProbe> run_highres();

/// plane3d: the 3D planar wall at R/dx = 128 (4.4e6 particles in the support of the wall
/// probe), the discrete fluid term and its error at the wall probe; `probes` probes at
/// d/R = 0, 0.1, ... (threads: 8, the heavy evaluation split over `threads` threads). No NumPy
/// counterpart.
struct Plane3dResult {
  Scalar discrete = 0, exact = 0;
  Scalar E_dx = 0;
  long long particles = 0;
};
Plane3dResult run_plane3d(int threads = 1, int probes = 1);

/// edge3d: the cube [0, 6R]^3 of mesh_wall.hpp (fluid inside) at R/dx = R/dl = 32, the lattice
/// offset by half a spacing, the field sin(0.7x + 0.4y + 0.5z + 0.3), one probe on a face centre
/// (0, 3R, 3R), an edge (0, 0, 3R) or the corner (0, 0, 0), and the 3D plane with the same lattice
/// and field about its probe (the phase moved by k.(0, 3R, 3R)): each evaluated whole (references
/// and sums, all errors) by a fresh evaluator. No NumPy counterpart.
enum class Edge3dProbe { plane, face, edge, corner };
struct Edge3dResult {
  Scalar F = 0, B = 0;        ///< the references, over gamma
  Scalar fluid_discrete = 0;  ///< over gamma
  Scalar E_dx = 0, E_dl = 0;  ///< relative
  long long particles = 0, face_points = 0;
  Scalar fluid_seconds = 0, boundary_seconds = 0;  ///< the engine's cost fields of the sums
};
Edge3dResult run_edge3d(Edge3dProbe probe);

/// threads: the disorder workload's 15 scenes (200 realizations x 11 probes) at R/dx = 16, 14,
/// 12, 10, 8 (descending, so the largest points do not end the sweep alone), as a sweep with
/// `threads` threads evaluates them (one shared Evaluator, scenes claimed in order and finished
/// at once), and its checksum (sum of the E_dx means).
struct DisorderSweepResult {
  Scalar checksum = 0;
  long long fluid_terms = 0;  ///< discrete fluid terms computed: the same for every count
};
DisorderSweepResult run_disorder_sweep(int threads);

/// disorder_cost: the cost of one interaction (fluid_seconds over particles x realizations,
/// summed over the probes d/R = 0 and 0.5; the best of 5 evaluations) of the disordered sum at
/// R/dx = 75, sigma = 0.02 R, 200 realizations (the draw included), and of the ordered sum at
/// R/dx = 2048. No NumPy counterpart.
struct DisorderCost {
  Scalar disordered_seconds = 0, ordered_seconds = 0;  ///< per interaction
};
DisorderCost run_disorder_cost();

}  // namespace sphbim::bench
