#pragma once
// The discretized scene about a probe as a picture, the paper's Fig. 1: the wall (hatched on its
// solid side), its faces with their end ticks and quadrature points (filled in the support,
// hollow outside it, each with its normal), the particles in the support (one realization under
// disorder), the support circle, the probes (the probe line, the drawn probe highlighted), a scale
// bar and a legend with R/dx, R/dl, the disorder and the counts. Everything comes from
// sphbim::discretize, the engine's own generators. One self-contained SVG (no external file, no
// script); scene_html wraps it in a minimal page.
//
// The elements carry classes a reader (or a test) can count: circle.particle, circle.face-point
// (with .in-support or .outside), line.face, line.face-end, line.normal, circle.support,
// circle.probe (the drawn one also .selected), line.probe-line, path.wall, path.wall-hatch.

#include <cstddef>
#include <string>

#include "sphbim/discretization.hpp"
#include "sphbim/scene.hpp"

namespace sphbim::report {

/// The paper's Fig. 1 configuration: the default scene with R/dx = 3, R/dl = 1.5, disorder
/// delta = sigma / R = 0.05 (relative to R, one realization) and eleven probes every R/10 on the
/// wall's normal segment of length R.
Scene fig1_scene();

/// The most particles a picture draws: `sphbim scene` and the service refuse scenes needing
/// more (as the engine's --max-particles, key particles.R_over_dx).
inline constexpr std::int64_t kMaxDrawnParticles = 200'000;

/// The SVG document of `d`, the discretization of `scene` (for the caption's R/dx and R/dl).
std::string scene_svg(const Scene& scene, const SceneDiscretization& d);

/// A minimal HTML page holding scene_svg inline, with `title` as its heading.
std::string scene_html(const Scene& scene, const SceneDiscretization& d, const std::string& title);

}  // namespace sphbim::report
