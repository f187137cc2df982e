#include "numerics/polar_integrator.hpp"

#include <charconv>

namespace sphbim::detail {
namespace {

/// Radians of phase per initial panel: K15 is exact to degree 22, so a panel of two radians of a
/// sine is integrated to round-off from the first rule on.
constexpr Scalar kPhasePerPanel = 2.0;
constexpr int kMaxPanels = 4000;

Scalar wrap_angle(Scalar theta, Scalar from) {
  while (theta < from) theta += 2.0 * kPi;
  while (theta >= from + 2.0 * kPi) theta -= 2.0 * kPi;
  return theta;
}

}  // namespace

std::string sci(Scalar x) {
  char buffer[32];
  const auto [end, error] =
      std::to_chars(buffer, buffer + sizeof buffer, x, std::chars_format::scientific, 2);
  return error == std::errc{} ? std::string(buffer, end) : std::string("?");
}

void add_line_panels(Scalar a, Scalar b, Scalar rate, bool oscillates,
                     std::vector<Scalar>& breaks) {
  breaks.push_back(a);
  const Scalar span = b - a, scale = std::abs(rate) * span;
  if (oscillates && scale > kPhasePerPanel) {
    const int n = std::min(kMaxPanels, static_cast<int>(std::ceil(scale / kPhasePerPanel)));
    for (int i = 1; i < n; ++i) breaks.push_back(a + span * i / n);
  } else if (!oscillates && scale > 1.0) {
    const Scalar w = 1.0 / std::abs(rate);
    std::vector<Scalar> offsets;
    for (Scalar o = w; o < span; o *= 2.0) offsets.push_back(o);
    if (rate < 0) {  // largest at a
      for (const Scalar o : offsets) breaks.push_back(a + o);
    } else {  // largest at b
      for (auto it = offsets.rbegin(); it != offsets.rend(); ++it) breaks.push_back(b - *it);
    }
  }
  breaks.push_back(b);
}

std::vector<Sector> sectors_of(const Section& section) {
  const Vec2& x = section.x;
  // 1. Sector ends: the directions of the chords' ends (vertices and support crossings). An end
  // at x itself has no direction; the piece's other end gives it.
  std::vector<Scalar> angles;
  for (const SectionPiece& p : section.pieces) {
    for (const Scalar s : {p.s_lo, p.s_hi}) {
      const Vec2 r = p.origin + s * p.tangent - x;
      if (r.squaredNorm() > 0.0) angles.push_back(std::atan2(r.y(), r.x()));
    }
  }
  if (angles.empty()) angles.push_back(0.0);
  const Scalar a0 = *std::min_element(angles.begin(), angles.end());
  if (section.axial) {  // |sin theta| has its kink on the axis
    angles.push_back(wrap_angle(0.0, a0));
    angles.push_back(wrap_angle(kPi, a0));
  }
  std::sort(angles.begin(), angles.end());
  angles.erase(std::unique(angles.begin(), angles.end()), angles.end());
  angles.push_back(angles.front() + 2.0 * kPi);
  std::vector<Sector> sectors;
  for (std::size_t i = 0; i + 1 < angles.size(); ++i) {
    const Scalar a = angles[i], b = angles[i + 1];
    if (!(b > a)) continue;
    // 2. The pieces a ray of this sector crosses, in order, seen at its middle direction.
    const Scalar mid = 0.5 * (a + b);
    const Vec2 em(std::cos(mid), std::sin(mid));
    std::vector<std::pair<Scalar, std::pair<Vec2, Scalar>>> hits;
    for (const SectionPiece& p : section.pieces) {
      const Scalar d = (x - p.origin).dot(p.normal), en = em.dot(p.normal);
      if (en == 0.0) continue;
      const Scalar r = -d / en;
      if (!(r > 0.0 && r < 1.0)) continue;
      const Scalar s = (x + r * em - p.origin).dot(p.tangent);
      if (s >= p.s_lo && s <= p.s_hi) hits.push_back({r, {p.normal, d}});
    }
    std::sort(hits.begin(), hits.end(),
              [](const auto& u, const auto& v) { return u.first < v.first; });
    // 3. Whether a ray leaves x into the fluid: certain off the wall. On it, the side of the
    // longest interval of the middle ray is asked (its middle is the point farthest from the
    // pieces it crosses) and the parity of the crossings before it gives the side of the first:
    // a point a round-off away from x would be no answer.
    bool starts_inside = true;
    if (section.on_wall) {
      std::size_t longest = 0;
      Scalar length = -1, middle = 0;
      for (std::size_t j = 0; j <= hits.size(); ++j) {
        const Scalar from = j == 0 ? 0.0 : hits[j - 1].first;
        const Scalar to = j == hits.size() ? 1.0 : hits[j].first;
        if (to - from > length) {
          length = to - from;
          longest = j;
          middle = 0.5 * (from + to);
        }
      }
      const Vec2 p = x + middle * em;
      starts_inside = section.geometry->contains(Vec3(p.x(), p.y(), 0.0)) != (longest % 2 == 1);
    }
    Sector sector{a, b, {}, starts_inside};
    for (const auto& h : hits) sector.crossed.push_back(h.second);
    sectors.push_back(std::move(sector));
  }
  return sectors;
}

std::vector<Scalar> angular_breaks(const std::vector<Sector>& sectors, const FieldVariation& v) {
  const Scalar kR = v.k.norm();
  // Rays across the wave vector, where exp(k . y) is constant along the ray: a layer's ray
  // integrals change character there, as at the sector ends.
  std::vector<Scalar> features;
  for (const Sector& s : sectors) features.push_back(s.a);
  features.push_back(sectors.back().b);
  if (kR > 0.0 && !v.oscillates) {
    const Scalar theta_k = std::atan2(v.k.y(), v.k.x()), from = sectors.front().a;
    features.push_back(wrap_angle(theta_k + 0.5 * kPi, from));
    features.push_back(wrap_angle(theta_k - 0.5 * kPi, from));
  }
  std::vector<Scalar> breaks;
  for (const Sector& s : sectors) {
    const Scalar span = s.b - s.a;
    breaks.push_back(s.a);
    if (v.oscillates) {
      // The field along the arc of radius 1, and the angle itself: two radians a panel.
      const int n = std::clamp(static_cast<int>(std::ceil((kR + 1.0) * span / kPhasePerPanel)), 1,
                               kMaxPanels);
      for (int i = 1; i < n; ++i) breaks.push_back(s.a + span * i / n);
    } else if (kR > 1.0) {
      // A layer: panels graded from 1 / kR about every feature inside or at the ends.
      for (const Scalar f : features) {
        if (f < s.a || f > s.b) continue;
        if (f > s.a && f < s.b) breaks.push_back(f);
        for (Scalar o = 1.0 / kR; o < span; o *= 2.0) {
          if (f - o > s.a && f - o < s.b) breaks.push_back(f - o);
          if (f + o > s.a && f + o < s.b) breaks.push_back(f + o);
        }
      }
    } else {
      const int n = std::max(1, static_cast<int>(std::ceil(span / kPhasePerPanel)));
      for (int i = 1; i < n; ++i) breaks.push_back(s.a + span * i / n);
    }
  }
  breaks.push_back(sectors.back().b);
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
  return breaks;
}

std::vector<PieceFromProbe> pieces_from_probe(const Section& section) {
  std::vector<PieceFromProbe> out;
  for (const SectionPiece& p : section.pieces) {
    const Vec2 v = section.x - p.origin;
    const Scalar d = v.dot(p.normal), delta = std::abs(d);
    if (!(delta < 1.0)) continue;
    const Scalar L = std::sqrt((1.0 - delta) * (1.0 + delta));
    if (!(L > 0.0)) continue;
    const Scalar foot = v.dot(p.tangent);
    PieceFromProbe f;
    f.foot = section.x - d * p.normal;
    f.tangent = p.tangent;
    f.normal = p.normal;
    f.delta = delta;
    f.L = L;
    f.sigma_lo = std::clamp((p.s_lo - foot) / L, -1.0, 1.0);
    f.sigma_hi = std::clamp((p.s_hi - foot) / L, -1.0, 1.0);
    if (f.sigma_hi > f.sigma_lo) out.push_back(f);
  }
  return out;
}

}  // namespace sphbim::detail
