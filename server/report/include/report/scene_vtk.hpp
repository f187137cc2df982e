#pragma once
// A discretized 3D scene about a probe as a VTK XML PolyData file (.vtp) that ParaView opens:
// the wall's triangles, the face quadrature points in the probe's support with their normals
// out of the fluid and their weights, the particles in the support (one realization under
// disorder) and the probes. Everything comes from sphbim::discretize, the engine's own
// generators, so the counts are the evaluation's (Cost::particles, Cost::faces).
//
// One piece of points and cells. The wall's vertices and triangles (Polys) come first, then one
// vertex cell (Verts) per face point, particle and probe. The point and cell array "role" tells
// them apart, for ParaView's Threshold filter: 0 the wall, 1 a face point, 2 a particle, 3 a
// probe, 4 the drawn probe. The point arrays "normal" (a face point's unit normal out of the
// fluid) and "weight" (its area) are zero elsewhere. Positions are the scene frame's, written
// with 17 significant digits.

#include <string>

#include "sphbim/discretization.hpp"

namespace sphbim::report {

/// The roles of the points and cells of scene_vtp.
enum class VtkRole : int { wall = 0, face_point = 1, particle = 2, probe = 3, drawn_probe = 4 };

/// The .vtp document of `d`, the discretization of a 3D scene; InvalidScene (key "dimension")
/// for a 2D one, which scene_svg draws.
std::string scene_vtp(const SceneDiscretization& d);

}  // namespace sphbim::report
