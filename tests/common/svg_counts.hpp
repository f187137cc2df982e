#pragma once
// Counts the elements of a scene picture (report/scene_svg.hpp) by tag and exact class
// attribute, as the writer emits them: `<circle class="particle" ...`. The legend's symbols
// carry "legend ..." classes and are not counted.

#include <cstddef>
#include <string>

namespace sphbim::test_support {

inline std::size_t count_elements(const std::string& svg, const std::string& tag,
                                  const std::string& cls) {
  const std::string needle = "<" + tag + " class=\"" + cls + "\"";
  std::size_t n = 0;
  for (auto at = svg.find(needle); at != std::string::npos; at = svg.find(needle, at + 1)) ++n;
  return n;
}

/// The counts a test compares, in one struct.
struct SceneCounts {
  std::size_t particles = 0, face_points_in = 0, face_points_out = 0, faces = 0, face_ends = 0,
              normals = 0, probes = 0, selected = 0, support = 0;
  static SceneCounts of(const std::string& svg) {
    SceneCounts c;
    c.particles = count_elements(svg, "circle", "particle");
    c.face_points_in = count_elements(svg, "circle", "face-point in-support");
    c.face_points_out = count_elements(svg, "circle", "face-point outside");
    c.faces = count_elements(svg, "line", "face");
    c.face_ends = count_elements(svg, "line", "face-end");
    c.normals = count_elements(svg, "line", "normal");
    c.probes = count_elements(svg, "circle", "probe");
    c.selected = count_elements(svg, "circle", "probe selected");
    c.support = count_elements(svg, "circle", "support");
    return c;
  }
};

}  // namespace sphbim::test_support
