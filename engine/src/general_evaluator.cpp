#include "general_evaluator.hpp"

#include <cmath>

#include "scene_geometry.hpp"

namespace sphbim::detail {
namespace {

/// The fields whose gradients make up the quantity: one for a gradient, the divergence's two
/// components (its value is d u_x/dx + d u_y/dy, the x part of the first gradient plus the y
/// part of the second, in every term alike: the operator is linear in the field).
int field_count(const Scene& s) {
  return s.quantity == Quantity::divergence ? 2 : 1;
}
const Field& field_of(const Scene& s, int c) {
  if (s.quantity == Quantity::gradient) return s.field;
  return c == 0 ? s.vector_field.x : s.vector_field.y;
}

/// Kernel, fields, operator and the probe: what every term of the general path depends on.
TermKey general_key(const Scene& s, const Vec2& x) {
  TermKey key;
  key.add(static_cast<int>(s.kernel.type)).add(s.kernel.R).add(static_cast<int>(s.quantity));
  for (int c = 0; c < field_count(s); ++c) key.add_field(field_of(s, c));
  key.add(static_cast<int>(s.op)).add(x.x()).add(x.y());
  return key;
}

/// The wall the lattice and the references see. The plane's does not depend on the faces
/// (unlike wall_of's), so its terms are the same bits whichever faces come with them.
PolygonWall geometry_wall(const Scene& s) {
  if (s.wall == WallType::polygon) return wall_of(s);
  const Scalar R = s.kernel.R;
  return PolygonWall::open({Vec2(0.0, R), Vec2(0.0, -R)}, "wall");
}

}  // namespace

void GeneralEvaluator::clear() {
  references_.clear();
  fluid_.clear();
  boundary_.clear();
}

bool GeneralEvaluator::same_wall(const Scene& s) const {
  if (wall_type_ != s.wall) return false;
  if (s.wall == WallType::plane) return wall_R_ == s.kernel.R;  // geometry_wall's vertices
  return polygon_.closed == s.polygon.closed && polygon_.fluid == s.polygon.fluid &&
         polygon_.vertices == s.polygon.vertices;
}

SceneResult GeneralEvaluator::evaluate(const Scene& s, const Kernel& kernel,
                                       const TimingOptions& timing, WorkCounters& counters) {
  if (!same_wall(s) || entries() > 1'000'000) {
    clear();
    wall_type_ = s.wall;
    polygon_ = s.polygon;
    wall_R_ = s.kernel.R;
    geometry_ = geometry_wall(s);
  }
  const PolygonWall& geometry = *geometry_;
  // A polygon's faces lie on its geometry; the plane's depend on dl and the offset.
  const std::optional<PolygonWall> plane_faces =
      s.wall == WallType::plane ? std::optional<PolygonWall>(wall_of(s)) : std::nullopt;
  const PolygonWall& faces_wall = plane_faces ? *plane_faces : geometry;
  const Scalar R = s.kernel.R, dx = particle_spacing(s);
  const LatticeGeometry lattice = lattice_of(s);
  const GeneralFaces faces{R / s.faces.R_over_dl, s.faces.points_per_face};
  const int fields = field_count(s);
  const auto& want = s.outputs;
  const std::vector<Vec2> probes = probe_positions(s);
  SceneResult result;
  result.probes.reserve(probes.size());
  for (std::size_t p = 0; p < probes.size(); ++p) {
    const Vec2& x = probes[p];
    const TermKey key = general_key(s, x);
    pieces_in_support(geometry, x, R, near_);
    // 1. The references of this probe.
    Reference& ref = references_[key];
    if (!ref.initialized) {
      ref.gamma = wall_factor_at(s, kernel, geometry, near_, x);
      for (int c = 0; c < fields; ++c)
        ref.exact_gradient[c] =
            std::visit([&](const auto& f) { return Vec2(f.gradient(x)); }, field_of(s, c));
      ref.initialized = true;
    }
    // Each reference once per field of the quantity, with the sum of their error estimates.
    auto per_field = [&](auto&& reference, Scalar* error) {
      PerField v{};
      for (int c = 0; c < fields; ++c) {
        const VectorReference r = reference(field_of(s, c));
        v[c] = r.value;
        if (error) *error += r.error_estimate;
      }
      return v;
    };
    if (want.needs_fluid_exact() && !ref.fluid) {
      ref.fluid_error = 0;
      ref.fluid = per_field(
          [&](const Field& f) { return fluid_reference(kernel, f, s.op, geometry, near_, x); },
          &ref.fluid_error);
      ++counters.fluid_exact;
    }
    if (want.needs_boundary_exact() && !ref.boundary) {
      ref.boundary_error = 0;
      ref.boundary = per_field(
          [&](const Field& f) { return boundary_reference(kernel, f, s.op, near_, x); },
          &ref.boundary_error);
      ++counters.boundary_exact;
    }
    if (want.E_smooth && !ref.smoothed) {
      ref.smoothed = per_field(
          [&](const Field& f) { return smoothed_reference(kernel, f, geometry, near_, x); },
          nullptr);
    }
    // 2. The discrete sums: the sites and face points inside the support, then one sum per
    // field over them. Their generation is part of the cost timed.
    Discrete* fluid = nullptr;
    bool fluid_reused = false;
    if (want.needs_fluid_discrete()) {
      const bool disordered = is_disordered(s);
      fluid = &fluid_[fluid_key(key, s)];
      fluid_reused = fluid->computed;
      if (fluid_reused) {
        ++counters.cache_hits;
      } else {
        Discrete d;
        const int realizations = effective_realizations(s);
        d.values.assign(realizations, PerField{});
        std::int64_t points = 0;
        const Timed t = time_repeated(timing, [&] {
          points = 0;
          if (!disordered) {
            fluid_sites(geometry, near_, lattice, x, R, sites_);
            for (int c = 0; c < fields; ++c) {
              const VectorSample v = fluid_sum(kernel, field_of(s, c), s.op, sites_, dx, x);
              d.values[0][c] = v.value;
              points = v.points;
            }
            return;
          }
          // The sites within reach of the support once, then each realization displaces them.
          const Scalar margin = kDisorderReachInSigmas * sigma_absolute(s);
          pieces_in_support(geometry, x, R + margin, near_reach_);
          fluid_sites(geometry, near_reach_, lattice, x, R + margin, sites_, &indices_);
          for (int r = 0; r < realizations; ++r) {
            const DisorderDraw draw{sigma_absolute(s), s.particles.disorder.seed,
                                    static_cast<std::uint64_t>(r), margin};
            displace_sites(geometry, s.wall == WallType::plane, sites_, indices_, draw,
                           particles_);
            for (int c = 0; c < fields; ++c) {
              const VectorSample v = fluid_sum(kernel, field_of(s, c), s.op, particles_, dx, x);
              d.values[r][c] = v.value;
              if (c == 0) points += v.points;
            }
          }
        });
        d.points = static_cast<Scalar>(points) / realizations;
        d.seconds = t.seconds;
        d.repetitions = t.repetitions;
        d.computed = true;
        *fluid = d;
        counters.particles_generated += points;
        ++counters.fluid_discrete;
      }
    }
    Discrete* boundary = nullptr;
    bool boundary_reused = false;
    if (want.needs_boundary_discrete()) {
      boundary = &boundary_[boundary_key(key, s)];
      boundary_reused = boundary->computed;
      if (boundary_reused) {
        ++counters.cache_hits;
      } else {
        Discrete d;
        d.values.assign(1, PerField{});
        const Timed t = time_repeated(timing, [&] {
          pieces_in_support(faces_wall, x, R, near_faces_);
          face_points(near_faces_, faces, x, R, face_points_);
          for (int c = 0; c < fields; ++c) {
            const VectorSample v = boundary_sum(kernel, field_of(s, c), s.op, face_points_, x);
            d.values[0][c] = v.value;
            d.points = static_cast<Scalar>(v.points);
          }
        });
        d.seconds = t.seconds;
        d.repetitions = t.repetitions;
        d.computed = true;
        *boundary = d;
        counters.faces_generated += static_cast<std::int64_t>(d.points);
        ++counters.boundary_discrete;
      }
    }
    const Scalar d_over_R =
        s.probe_points.empty() ? s.probes_d_over_R[p] : geometry.distance(x) / R;
    result.probes.push_back(
        assemble(s, x, d_over_R, ref, fluid, fluid_reused, boundary, boundary_reused));
  }
  return result;
}

ProbeResult GeneralEvaluator::assemble(const Scene& s, const Vec2& x, Scalar d_over_R,
                                       const Reference& ref, const Discrete* fluid,
                                       bool fluid_reused, const Discrete* boundary,
                                       bool boundary_reused) {
  // The reported scalar of a term: the gradient's component along the direction, or the
  // divergence.
  const bool divergence = s.quantity == Quantity::divergence;
  auto scalar = [&](const PerField& v) {
    return divergence ? v[0].x() + v[1].y() : v[0].dot(s.direction);
  };
  const Scalar g = ref.gamma;
  ProbeResult out;
  out.d_over_R = d_over_R;
  out.position = x;
  out.gamma = g;
  out.exact_gradient = scalar(ref.exact_gradient);
  if (ref.fluid) out.fluid = {scalar(*ref.fluid) / g, 0, true, false, ref.fluid_error / g};
  if (ref.boundary)
    out.boundary = {scalar(*ref.boundary) / g, 0, true, false, ref.boundary_error / g};
  if (fluid) {
    CompensatedSum<Scalar> mean;
    for (const PerField& v : fluid->values) mean.add(scalar(v) / g);
    out.fluid.discrete = mean.value() / static_cast<Scalar>(fluid->values.size());
    out.fluid.has_discrete = true;
    out.cost.particles = std::llround(fluid->points);
    out.cost.fluid_seconds = fluid->seconds;
    out.cost.timing_repetitions = fluid->repetitions;
    out.cost.fluid_reused = fluid_reused;
    out.cost.realizations = static_cast<int>(fluid->values.size());
  }
  if (boundary) {
    out.boundary.discrete = scalar(boundary->values[0]) / g;
    out.boundary.has_discrete = true;
    out.cost.faces = std::llround(boundary->points);
    out.cost.boundary_seconds = boundary->seconds;
    out.cost.boundary_reused = boundary_reused;
  }
  const auto& want = s.outputs;
  const Scalar F = out.fluid.exact, B = out.boundary.exact, Bd = out.boundary.discrete;
  // An error over the realizations: a value for one, statistics for several.
  auto over_realizations = [&](auto&& error_of) {
    samples_.clear();
    for (const PerField& v : fluid->values) samples_.push_back(error_of(scalar(v) / g));
    return statistics(samples_);
  };
  if (want.E_dx && fluid && ref.fluid)
    out.E_dx = over_realizations([&](Scalar v) { return relative_error(F, v); });
  if (want.E_dl && boundary && ref.boundary) out.E_dl = single(relative_error(B, Bd));
  if (want.E_discr && fluid && boundary && ref.fluid && ref.boundary)
    out.E_discr = over_realizations(
        [&](Scalar v) -> std::optional<Scalar> { return (F + B) - (v + Bd); });
  if (want.E_smooth && ref.smoothed)
    out.E_smooth = single(out.exact_gradient - scalar(*ref.smoothed) / g);
  if (!divergence) {
    GradientVectors v;
    v.exact_gradient = ref.exact_gradient[0];
    if (ref.fluid) v.fluid_exact = (*ref.fluid)[0] / g;
    if (ref.boundary) v.boundary_exact = (*ref.boundary)[0] / g;
    if (fluid) {
      CompensatedSum<Vec2> mean;
      for (const PerField& f : fluid->values) mean.add(f[0] / g);
      v.fluid_discrete = mean.value() / static_cast<Scalar>(fluid->values.size());
    }
    if (boundary) v.boundary_discrete = boundary->values[0][0] / g;
    out.vectors = v;
  }
  return out;
}

}  // namespace sphbim::detail
