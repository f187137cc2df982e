#include "report/scene_svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "report/html.hpp"
#include "sphbim/kernel.hpp"

namespace sphbim::report {
namespace {

// The picture's layout in px: the drawing (a square about the probe), a scale bar under it, the
// legend on its right.
constexpr double kPlot = 560;
constexpr double kMargin = 20;
constexpr double kScaleBar = 34;
constexpr double kLegendWidth = 400;
constexpr double kWidth = kMargin + kPlot + kMargin + kLegendWidth;
constexpr double kHeight = kMargin + kPlot + kScaleBar;
// The drawing shows the support and this fraction of R around it.
constexpr double kViewMargin = 0.15;

/// Scene frame to picture: the square of half side (1 + kViewMargin) R about the probe, y up.
struct View {
  Vec2 lo, hi;
  double scale = 1;  ///< px per length
  double x(double X) const { return kMargin + (X - lo.x()) * scale; }
  double y(double Y) const { return kMargin + (hi.y() - Y) * scale; }
};

View view_about(const Vec2& probe, double R) {
  const double half = (1 + kViewMargin) * R;
  return {probe - Vec2(half, half), probe + Vec2(half, half), kPlot / (2 * half)};
}

/// A picture coordinate: two decimals are a hundredth of a px.
std::string px(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", v);
  return text;
}

/// A number of the caption: four significant digits, no trailing zeros.
std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", v == 0 ? 0.0 : v);  // no "-0"
  return text;
}

/// A straight piece of the wall, origin + s tangent for s in [lo, hi] (infinite for a ray), the
/// fluid on its left.
struct Piece {
  Vec2 origin, tangent;
  double lo, hi;
};

/// The pieces of the outline as the engine builds them (polygon_wall.hpp): the segments, and for
/// an open wall the rays beyond its first and last vertex.
std::vector<Piece> pieces_of(const WallOutline& wall) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  std::vector<Piece> out;
  const auto& v = wall.vertices;
  const std::size_t n = v.size();
  const std::size_t segments = wall.closed ? n : n - 1;
  for (std::size_t i = 0; i < segments; ++i) {
    const Vec2 d = v[(i + 1) % n] - v[i];
    out.push_back({v[i], d.normalized(), 0.0, d.norm()});
  }
  if (!wall.closed && n >= 2) {
    out.push_back({v[0], (v[1] - v[0]).normalized(), -inf, 0.0});
    out.push_back({v[n - 1], (v[n - 1] - v[n - 2]).normalized(), 0.0, inf});
  }
  return out;
}

/// The part of a piece inside the box [lo, hi] (Liang-Barsky); false when none.
bool clip(const Piece& p, const Vec2& lo, const Vec2& hi, double& s0, double& s1) {
  s0 = p.lo;
  s1 = p.hi;
  for (int a = 0; a < 2; ++a) {
    if (p.tangent[a] == 0.0) {
      if (p.origin[a] < lo[a] || p.origin[a] > hi[a]) return false;
      continue;
    }
    double t0 = (lo[a] - p.origin[a]) / p.tangent[a], t1 = (hi[a] - p.origin[a]) / p.tangent[a];
    if (t0 > t1) std::swap(t0, t1);
    s0 = std::max(s0, t0);
    s1 = std::min(s1, t1);
  }
  return s0 < s1;
}

/// The unit normal into the fluid of a direction along the wall (the fluid on its left).
Vec2 left_of(const Vec2& t) {
  return {-t.y(), t.x()};
}

/// A point of a 2D discretization (z = 0) in the drawing's plane.
Vec2 in_plane(const Vec3& p) {
  return p.head<2>();
}

class Svg {
 public:
  explicit Svg(const View& view) : view_(view) {}

  void line(const Vec2& a, const Vec2& b, const char* cls) {
    out_ += "<line class=\"" + std::string(cls) + "\" x1=\"" + px(view_.x(a.x())) + "\" y1=\"" +
            px(view_.y(a.y())) + "\" x2=\"" + px(view_.x(b.x())) + "\" y2=\"" + px(view_.y(b.y())) +
            "\"/>\n";
  }
  void circle(const Vec2& c, double r_px, const char* cls, const std::string& title = "") {
    out_ += "<circle class=\"" + std::string(cls) + "\" cx=\"" + px(view_.x(c.x())) + "\" cy=\"" +
            px(view_.y(c.y())) + "\" r=\"" + px(r_px) + "\"";
    out_ += title.empty() ? "/>\n" : "><title>" + escape_markup(title) + "</title></circle>\n";
  }
  /// A path of closed polygons or open polylines in scene coordinates.
  void path(const std::vector<std::vector<Vec2>>& parts, bool closed, const char* cls) {
    std::string d;
    for (const auto& part : parts) {
      for (std::size_t i = 0; i < part.size(); ++i)
        d += (i == 0 ? "M" : " L") + px(view_.x(part[i].x())) + " " + px(view_.y(part[i].y()));
      if (closed) d += " Z";
      d += " ";
    }
    if (!d.empty()) out_ += "<path class=\"" + std::string(cls) + "\" d=\"" + d + "\"/>\n";
  }
  void raw(const std::string& text) { out_ += text; }
  const std::string& text() const { return out_; }
  const View& view() const { return view_; }

 private:
  View view_;
  std::string out_;
};

constexpr const char* kStyle = R"svg(<style>
.frame { fill: #ffffff; stroke: #999999; stroke-width: 1; }
.wall { fill: none; stroke: #333333; stroke-width: 2.5; stroke-linecap: round; }
.wall-hatch { fill: url(#hatch); stroke: none; }
.face { stroke: #b03a2e; stroke-width: 4; stroke-opacity: 0.55; }
.face-end { stroke: #333333; stroke-width: 1.5; }
.face-point.in-support { fill: #d62728; stroke: #7b1113; stroke-width: 1; }
.face-point.outside { fill: #ffffff; stroke: #d62728; stroke-width: 1.2; }
.normal { stroke: #d62728; stroke-width: 1.2; marker-end: url(#arrow); }
.particle { fill: #1f77b4; fill-opacity: 0.85; stroke: none; }
.support { fill: #1f77b4; fill-opacity: 0.04; stroke: #1f77b4; stroke-width: 1.2; stroke-dasharray: 6 4; }
.probe-line { stroke: #2ca02c; stroke-width: 1.5; }
.probe { fill: #ffffff; stroke: #2ca02c; stroke-width: 1.5; }
.probe.selected { fill: #ff7f0e; stroke: #000000; stroke-width: 1.5; }
.scale { stroke: #222222; stroke-width: 2; }
text { font-family: sans-serif; font-size: 13px; fill: #222222; }
text.heading { font-size: 15px; font-weight: bold; }
.legend.particle { fill: #1f77b4; }
.legend.face-point { fill: #d62728; stroke: #7b1113; }
.legend.outside { fill: #ffffff; stroke: #d62728; }
.legend.face { stroke: #b03a2e; stroke-width: 4; stroke-opacity: 0.55; }
.legend.support { fill: none; stroke: #1f77b4; stroke-dasharray: 6 4; }
.legend.probe { fill: #ff7f0e; stroke: #000000; }
.legend.wall-hatch { fill: url(#hatch); stroke: #333333; }
</style>
<defs>
<pattern id="hatch" width="8" height="8" patternUnits="userSpaceOnUse" patternTransform="rotate(45)">
<rect width="8" height="8" fill="#eeeeee"/><line x1="0" y1="0" x2="0" y2="8" stroke="#888888" stroke-width="2"/>
</pattern>
<marker id="arrow" viewBox="0 0 10 10" refX="9" refY="5" markerWidth="5" markerHeight="5" orient="auto">
<path d="M0 0 L10 5 L0 10 Z" fill="#d62728"/>
</marker>
</defs>
)svg";

/// The wall: each piece within the view, hatched on its solid side.
void draw_wall(Svg& svg, const SceneDiscretization& d) {
  const View& v = svg.view();
  const double R = d.support_radius, band = 0.06 * R;
  // A little beyond the view, so that no end of a clipped piece shows.
  const Vec2 pad(0.2 * R, 0.2 * R);
  std::vector<std::vector<Vec2>> lines, bands;
  for (const Piece& p : pieces_of(d.wall)) {
    double s0 = 0, s1 = 0;
    if (!clip(p, v.lo - pad, v.hi + pad, s0, s1)) continue;
    const Vec2 a = p.origin + s0 * p.tangent, b = p.origin + s1 * p.tangent;
    const Vec2 into_solid = -band * left_of(p.tangent);
    lines.push_back({a, b});
    bands.push_back({a, b, b + into_solid, a + into_solid});
  }
  svg.path(bands, true, "wall-hatch");
  svg.path(lines, false, "wall");
}

/// The faces reaching into the support, their end ticks, their points and normals.
void draw_faces(Svg& svg, const SceneDiscretization& d) {
  const double tick = 7 / svg.view().scale, arrow = 20 / svg.view().scale;
  for (const DiscreteFace& f : d.faces) {
    svg.line(f.start, f.end, "face");
    for (const Vec2& end : {f.start, f.end})
      svg.line(end - tick * f.normal_out, end + tick * f.normal_out, "face-end");
  }
  for (const FaceQuadraturePoint& q : d.face_points) {
    if (q.in_support)
      svg.line(in_plane(q.position), in_plane(q.position + arrow * q.normal_out), "normal");
  }
  for (const FaceQuadraturePoint& q : d.face_points) {
    const std::string title =
        std::string(q.in_support ? "face point in the support" : "face point outside the support") +
        ": (" + number(q.position.x()) + ", " + number(q.position.y()) + "), weight " +
        number(q.weight) + ", normal out (" + number(q.normal_out.x()) + ", " +
        number(q.normal_out.y()) + ")";
    svg.circle(in_plane(q.position), 3.5,
               q.in_support ? "face-point in-support" : "face-point outside", title);
  }
}

/// The particles in the support, sized by the spacing.
void draw_particles(Svg& svg, const Scene& scene, const SceneDiscretization& d) {
  const double dx = d.support_radius / scene.particles.R_over_dx;
  const double r = std::clamp(0.18 * dx * svg.view().scale, 0.7, 5.0);
  for (const Vec3& p : d.particles) svg.circle(in_plane(p), r, "particle");
}

/// Whether the probes lie on one line (the plane's probe segment, or a segment of points).
bool collinear(const std::vector<Vec3>& probes, double R) {
  std::vector<Vec2> p;
  for (const Vec3& q : probes) p.push_back(in_plane(q));
  if (p.size() < 2) return false;
  const Vec2 t = p.back() - p.front();
  if (t.norm() < 1e-12 * R) return false;
  const Vec2 n = left_of(t.normalized());
  return std::all_of(p.begin(), p.end(),
                     [&](const Vec2& q) { return std::abs((q - p.front()).dot(n)) < 1e-9 * R; });
}

/// The support circle of the drawn probe.
void draw_support(Svg& svg, const SceneDiscretization& d) {
  svg.circle(in_plane(d.probes[d.probe]), d.support_radius * svg.view().scale, "support");
}

/// The probes on top, the drawn one highlighted.
void draw_probes(Svg& svg, const SceneDiscretization& d) {
  const Vec2 x = in_plane(d.probes[d.probe]);
  if (collinear(d.probes, d.support_radius))
    svg.line(in_plane(d.probes.front()), in_plane(d.probes.back()), "probe-line");
  for (std::size_t p = 0; p < d.probes.size(); ++p) {
    const std::string title = "probe " + std::to_string(p) + " at (" + number(d.probes[p].x()) +
                              ", " + number(d.probes[p].y()) + ")";
    if (p != d.probe) svg.circle(in_plane(d.probes[p]), 3, "probe", title);
  }
  svg.circle(x, 5, "probe selected",
             "probe " + std::to_string(d.probe) + " at (" + number(x.x()) + ", " + number(x.y()) +
                 "), its support drawn");
}

std::string text_at(double x, double y, const std::string& text, const char* cls = nullptr) {
  return "<text x=\"" + px(x) + "\" y=\"" + px(y) + "\"" +
         (cls ? " class=\"" + std::string(cls) + "\"" : std::string()) + ">" + escape_markup(text) +
         "</text>\n";
}

/// What the wall is, in words.
std::string wall_words(const Scene& scene, const SceneDiscretization& d) {
  if (std::holds_alternative<PlaneWall>(scene.wall)) return "wall: the plane x = 0, fluid x > 0";
  const auto& p = std::get<PolygonSpec>(scene.wall);
  return std::string("wall: ") + (p.closed ? "closed" : "open") + " polygon, " +
         std::to_string(d.wall.vertices.size()) + " vertices" +
         (p.closed ? (p.fluid == FluidSide::inside ? ", fluid inside" : ", fluid outside") : "");
}

/// The scale bar under the drawing and the legend on its right.
void draw_legend(Svg& svg, const Scene& scene, const SceneDiscretization& d) {
  const double R = d.support_radius, bar = R * svg.view().scale;
  const double y_bar = kMargin + kPlot + 14;
  std::string out;
  out += "<line class=\"scale\" x1=\"" + px(kMargin) + "\" y1=\"" + px(y_bar) + "\" x2=\"" +
         px(kMargin + bar) + "\" y2=\"" + px(y_bar) + "\"/>\n";
  out += text_at(kMargin + bar + 8, y_bar + 4, "R = " + number(R));

  const double x0 = 2 * kMargin + kPlot;
  double y = kMargin + 14;
  auto line_of_text = [&](const std::string& text, const char* cls = nullptr) {
    out += text_at(x0, y, text, cls);
    y += 19;
  };
  const Vec2 x = in_plane(d.probes[d.probe]);
  line_of_text("The discretized scene about probe " + std::to_string(d.probe), "heading");
  line_of_text("R/dx = " + number(scene.particles.R_over_dx) + ", R/dl = " +
               number(scene.faces.R_over_dl) + ", " + std::to_string(scene.faces.points_per_face) +
               (scene.faces.points_per_face == 1 ? " point" : " points") + " per face");
  if (d.sigma > 0) {
    line_of_text("disorder δ = σ/R = " + number(d.sigma / R) + ": realization " +
                 std::to_string(d.realization) + " of " + std::to_string(d.realizations));
  } else {
    line_of_text("no disorder: the lattice itself");
  }
  std::string where = "probe " + std::to_string(d.probe) + " of " +
                      std::to_string(d.probes.size()) + " at (" + number(x.x()) + ", " +
                      number(x.y()) + ")";
  if (std::holds_alternative<PlaneWall>(scene.wall)) where += ", d/R = " + number(x.x() / R);
  line_of_text(where);
  line_of_text(wall_words(scene, d));
  line_of_text(std::string("kernel ") + to_string(scene.kernel.type) +
               ", support R = " + number(R));
  y += 10;
  // The key: a symbol, then what it is and how many.
  auto key = [&](const std::string& symbol, const std::string& text) {
    out += "<g transform=\"translate(" + px(x0 + 8) + " " + px(y - 4) + ")\">" + symbol + "</g>";
    out += text_at(x0 + 24, y, text);
    y += 21;
  };
  key("<circle class=\"legend particle\" r=\"3.5\"/>",
      "particles in the support: " + std::to_string(d.particles.size()));
  key("<circle class=\"legend face-point\" r=\"3.5\"/>",
      "face points in the support: " + std::to_string(d.face_points_in_support()) +
          ", with their normals");
  key("<circle class=\"legend outside\" r=\"3.5\"/>",
      "face points outside it: " + std::to_string(static_cast<std::int64_t>(d.face_points.size()) -
                                                  d.face_points_in_support()));
  key("<line class=\"legend face\" x1=\"-8\" y1=\"0\" x2=\"8\" y2=\"0\"/>",
      "faces reaching into it: " + std::to_string(d.faces.size()) + ", ends ticked");
  key("<circle class=\"legend support\" r=\"7\"/>", "the support, radius R");
  key("<circle class=\"legend probe\" r=\"4\"/>",
      "probes: " + std::to_string(d.probes.size()) + ", the drawn one filled");
  key("<rect class=\"legend wall-hatch\" x=\"-8\" y=\"-6\" width=\"16\" height=\"12\"/>",
      "the wall, hatched on its solid side");
  svg.raw(out);
}

std::string svg_document(const Scene& scene, const SceneDiscretization& d, bool standalone) {
  if (d.dimension != 2)
    throw InvalidScene(
        "dimension",
        "a picture draws 2D scenes; a 3D scene is written as VTK (sphbim scene --vtk)");
  Svg svg(view_about(in_plane(d.probes[d.probe]), d.support_radius));
  std::string head = standalone ? "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" : "";
  head += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + px(kWidth) + "\" height=\"" +
          px(kHeight) + "\" viewBox=\"0 0 " + px(kWidth) + " " + px(kHeight) + "\">\n";
  head +=
      "<title>sphbim: the discretized scene about probe " + std::to_string(d.probe) + "</title>\n";
  head += kStyle;
  head += "<clipPath id=\"plot\"><rect x=\"" + px(kMargin) + "\" y=\"" + px(kMargin) +
          "\" width=\"" + px(kPlot) + "\" height=\"" + px(kPlot) + "\"/></clipPath>\n";
  head += "<rect class=\"frame\" x=\"" + px(kMargin) + "\" y=\"" + px(kMargin) + "\" width=\"" +
          px(kPlot) + "\" height=\"" + px(kPlot) + "\"/>\n";
  svg.raw(head + "<g clip-path=\"url(#plot)\">\n");
  draw_wall(svg, d);
  draw_support(svg, d);
  draw_particles(svg, scene, d);
  draw_faces(svg, d);
  draw_probes(svg, d);
  svg.raw("</g>\n");
  draw_legend(svg, scene, d);
  svg.raw("</svg>\n");
  return svg.text();
}

}  // namespace

Scene fig1_scene() {
  Scene s;
  s.particles.R_over_dx = 3;
  s.faces.R_over_dl = 1.5;
  s.particles.disorder.sigma = 0.05;
  s.particles.disorder.relative_to = SigmaRelativeTo::R;
  s.probes = NormalProbes{{0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0}};
  return s;
}

std::string scene_svg(const Scene& scene, const SceneDiscretization& d) {
  return svg_document(scene, d, true);
}

std::string scene_html(const Scene& scene, const SceneDiscretization& d, const std::string& title) {
  std::string page = "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  page += "<title>" + escape_markup(title) + "</title>\n";
  page += "<style>body { font-family: sans-serif; margin: 1em 2em; color: #222; }</style>\n";
  page += "</head>\n<body>\n<h1>" + escape_markup(title) + "</h1>\n";
  page += svg_document(scene, d, false);
  page += "</body>\n</html>\n";
  return page;
}

}  // namespace sphbim::report
