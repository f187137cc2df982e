#include "sphbim/evaluator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <unordered_map>

#include "geometry/wall_geometry.hpp"
#include "numerics/disorder.hpp"
#include "numerics/quadrature.hpp"
#include "numerics/references.hpp"
#include "numerics/sums.hpp"
#include "pipeline/scene_checks.hpp"
#include "pipeline/statistics.hpp"
#include "pipeline/term_key.hpp"
#include "pipeline/timing.hpp"

namespace sphbim {
namespace {

using detail::ProbeKey;
using detail::SumKey;
using detail::TermKeyHash;

/// Per field of the quantity, a vector in units of R: the gradient's one field, or the
/// divergence's two components (its value is du_x/dx + du_y/dy, the x part of the first
/// gradient plus the y part of the second, in every term alike: the operator is linear in the
/// field).
using PerField = std::array<Vec3, 2>;

/// A scene as the pipeline evaluates it: lengths in units of R, the fields scaled to them.
struct UnitScene {
  Scalar R = 1;
  Kernel kernel = WendlandC2(1.0, 2);
  std::vector<Field> fields;  ///< phi(R y) of each field of the quantity
  std::vector<Vec3> probes;   ///< in units of R
  detail::Lattice lattice;
  detail::FaceLayout faces;
  Scalar sigma = 0;  ///< of the disorder, in units of R
  int realizations = 1;
};

/// Fills `u` for the scene, reusing its storage: a sweep does this once per point.
void fill_unit_scene(const Scene& s, UnitScene& u) {
  u.R = s.kernel.R;
  u.kernel = make_kernel(s.kernel.type, 1.0, s.dimension);
  u.fields.clear();
  if (const auto* g = std::get_if<Gradient>(&s.quantity)) {
    u.fields.push_back(detail::field_in_units_of(g->field, u.R));
  } else {
    const auto& d = std::get<Divergence>(s.quantity);
    u.fields.push_back(detail::field_in_units_of(d.field.x, u.R));
    u.fields.push_back(detail::field_in_units_of(d.field.y, u.R));
  }
  u.probes.clear();
  if (const auto* n = std::get_if<NormalProbes>(&s.probes)) {
    for (const Scalar d : n->d_over_R) u.probes.emplace_back(d, 0.0, 0.0);
  } else {
    for (const Vec3& p : std::get<PointProbes>(s.probes).points) u.probes.push_back(p / u.R);
  }
  u.lattice = detail::lattice_of(s);
  detail::update_face_layout(s, u.faces);
  u.sigma = detail::disorder_sigma_over_R(s);
  u.realizations = u.sigma > 0.0 ? s.particles.disorder.realizations : 1;
}

/// Kernel, fields, operator and the probe: what every term depends on. The wall is not in the
/// keys: the caches are emptied whenever it changes.
void set_probe_key(const Scene& s, const UnitScene& u, const Vec3& x, ProbeKey& key) {
  key.clear();
  key.add(s.dimension).add(static_cast<int>(s.kernel.type)).add(static_cast<int>(s.op));
  key.add(static_cast<int>(s.quantity.index()));
  for (const Field& f : u.fields) key.add_field(f);
  key.add_all(x);
}

/// A fluid term depends on its probe's key and on the particles, nothing else.
SumKey fluid_key(const Scene& s, const UnitScene& u) {
  SumKey key;
  key.add(s.particles.R_over_dx).add_all(s.particles.offset).add(u.sigma);
  if (u.sigma > 0.0)
    key.add(static_cast<std::uint64_t>(s.particles.disorder.seed)).add(u.realizations);
  return key;
}

/// A boundary term depends on its probe's key and on the faces, nothing else.
SumKey boundary_key(const Scene& s) {
  SumKey key;
  key.add(s.faces.R_over_dl).add(s.faces.offset).add(s.faces.points_per_face);
  return key;
}

struct Reference {
  bool initialized = false;  ///< false while (or if) computing it threw
  detail::WallFactorAt wall;
  PerField exact_gradient{};
  std::optional<PerField> fluid, boundary, smoothed;
  Scalar fluid_error = 0, boundary_error = 0;  ///< estimates, summed over the fields
  bool affine = false;                         ///< every field affine: no smoothing error
};

struct Discrete {
  bool computed = false;         ///< false while (or if) computing it threw
  std::vector<PerField> values;  ///< per realization of the disorder (one when ordered)
  Scalar points = 0;             ///< mean over the realizations
  Scalar runs = 0;               ///< SIMD loops of the sum, mean over the realizations
  Scalar seconds = 0;
  int repetitions = 1;
};

/// A term and whether it came from the cache.
struct Found {
  Discrete* entry = nullptr;
  bool reused = false;
};

/// Everything known at one probe key: its references, and its discrete terms by what they add
/// to the key. A cached point of a sweep hashes its probe once, then two keys of a few words.
struct ProbeTerms {
  Reference reference;
  std::unordered_map<SumKey, Discrete, TermKeyHash> fluid;
  std::unordered_map<SumKey, Discrete, TermKeyHash> boundary;
};

}  // namespace

struct Evaluator::Impl {
  EvaluatorOptions options;
  WorkCounters counters;
  // The wall the caches belong to, in units of R.
  std::unique_ptr<detail::WallGeometry> geometry;
  std::optional<detail::WallIdentity> wall;
  // Node-based maps: pointers to entries stay valid while others are inserted.
  std::unordered_map<ProbeKey, ProbeTerms, TermKeyHash> terms;
  std::size_t entries = 0;  ///< probe keys and discrete terms in `terms`
  // Scratch, reused across probes and scenes: a sweep calls evaluate per point, and allocation
  // would be most of its cost.
  UnitScene unit;
  std::vector<ProbeKey> keys;
  std::vector<ProbeTerms*> at;  ///< the terms of each probe of the scene
  std::vector<Found> fluid_found;
  std::vector<std::size_t> missing;
  std::vector<detail::Ball> balls;
  detail::ParticleCloud cloud;
  std::vector<std::vector<detail::Stretch>> stretches;  ///< per probe of a disordered sum
  std::vector<std::optional<Scalar>> samples;

  // Bounded memory for long sweeps: past this many entries, start afresh.
  static constexpr std::size_t kMaxEntries = 1'000'000;

  void forget_terms() {
    terms.clear();
    entries = 0;
  }

  /// 1. The scene's wall, validated once while scenes keep it, and the scene's other values.
  void prepare(const Scene& s) {
    detail::check_values(s, options.limits);
    if (!wall || !wall->same_as(s)) {
      forget_terms();
      wall.reset();
      geometry = detail::make_geometry(s, options.plane_as_polygon);
      wall = detail::WallIdentity::of(s);
    }
    detail::check_against_geometry(s, *geometry, options.limits);
    if (entries > kMaxEntries) forget_terms();
  }

  /// 2. The references of probe p.
  const Reference& reference(const Scene& s, std::size_t p) {
    Reference& ref = at[p]->reference;
    const Vec3& x = unit.probes[p];
    if (!ref.initialized) {
      ref.wall = geometry->wall_factor(unit.kernel, x);
      for (std::size_t c = 0; c < unit.fields.size(); ++c)
        ref.exact_gradient[c] = std::visit(
            [&](const auto& f) -> Vec3 {
              if (s.dimension == 3) return f.gradient(x);
              const Vec2 g = f.gradient(Vec2(x.x(), x.y()));
              return Vec3(g.x(), g.y(), 0.0);
            },
            unit.fields[c]);
      ref.affine = std::all_of(unit.fields.begin(), unit.fields.end(), [](const Field& f) {
        return std::holds_alternative<AffineField>(f);
      });
      ref.initialized = true;
    }
    const auto& want = s.outputs;
    detail::ReferenceRequest request;
    request.fluid = want.needs_fluid_exact() && !ref.fluid;
    request.boundary = want.needs_boundary_exact() && !ref.boundary;
    request.smoothed = want.E_smooth && !ref.smoothed;
    if (!request.fluid && !request.boundary && !request.smoothed) return ref;
    detail::Section section;
    geometry->section(x, section);
    PerField fluid_values{}, boundary_values{}, smoothed_values{};
    Scalar fluid_error = 0, boundary_error = 0;
    for (std::size_t c = 0; c < unit.fields.size(); ++c) {
      const detail::ReferenceSet r = detail::references(section, unit.kernel, unit.fields[c], s.op,
                                                        x, request, ref.wall.gamma);
      if (r.fluid) fluid_values[c] = r.fluid->value, fluid_error += r.fluid->error_estimate;
      if (r.boundary)
        boundary_values[c] = r.boundary->value, boundary_error += r.boundary->error_estimate;
      if (r.smoothed) smoothed_values[c] = r.smoothed->value;
    }
    if (request.fluid) {
      ref.fluid = fluid_values;
      ref.fluid_error = fluid_error;
      ++counters.fluid_exact;
    }
    if (request.boundary) {
      ref.boundary = boundary_values;
      ref.boundary_error = boundary_error;
      ++counters.boundary_exact;
    }
    if (request.smoothed) ref.smoothed = smoothed_values;
    return ref;
  }

  /// 3. The fluid sums of every probe; those not yet known are computed, a disordered
  /// realization once for all of them. Fills fluid_found (one per probe).
  void fluid_terms(const Scene& s) {
    fluid_found.assign(keys.size(), {});
    missing.clear();
    const SumKey key = fluid_key(s, unit);
    for (std::size_t p = 0; p < keys.size(); ++p) {
      const auto [it, inserted] = at[p]->fluid.try_emplace(key);
      entries += inserted;
      Discrete& entry = it->second;
      fluid_found[p] = {&entry, entry.computed};
      if (entry.computed) {
        ++counters.cache_hits;
      } else {
        missing.push_back(p);
      }
    }
    if (missing.empty()) return;
    if (unit.sigma > 0.0) {
      disordered_terms(s);
      return;
    }
    for (const std::size_t p : missing) {
      // The sites are generated inside the timed work: they are part of the sum's cost.
      *fluid_found[p].entry = timed_term([&](std::size_t c) {
        return detail::fluid_sum(unit.kernel, unit.fields[c], s.op, *geometry, unit.lattice,
                                 unit.probes[p]);
      });
      counters.particles_generated += static_cast<std::int64_t>(fluid_found[p].entry->points);
      ++counters.fluid_discrete;
    }
  }

  /// An ordered discrete term of every field, timed as TimingOptions asks: `sum(c)` gives field
  /// c's sample.
  template <class Sum>
  Discrete timed_term(Sum&& sum) {
    Discrete d;
    d.values.assign(1, PerField{});
    std::int64_t points = 0, runs = 0;
    const detail::Timed t = detail::time_repeated(options.timing, [&] {
      for (std::size_t c = 0; c < unit.fields.size(); ++c) {
        const detail::VectorSample v = sum(c);
        d.values[0][c] = v.value;
        points = v.points;
        runs = v.runs;
      }
    });
    d.points = static_cast<Scalar>(points);
    d.runs = static_cast<Scalar>(runs);
    d.seconds = t.seconds;
    d.repetitions = t.repetitions;
    d.computed = true;
    return d;
  }

  void disordered_terms(const Scene& s) {
    const Scalar reach = 1.0 + detail::kDisorderReachInSigmas * unit.sigma;
    const int realizations = unit.realizations;
    std::vector<Discrete> computed(missing.size());
    for (Discrete& d : computed) d.values.assign(realizations, PerField{});
    std::vector<Scalar> points(missing.size(), 0.0), runs(missing.size(), 0.0);
    stretches.resize(missing.size());
    std::int64_t generated = 0;
    const detail::Timed t = detail::time_repeated(options.timing, [&] {
      generated = 0;
      std::fill(points.begin(), points.end(), 0.0);
      std::fill(runs.begin(), runs.end(), 0.0);
      // The sites, and which of them each probe sums, are the same for every realization.
      balls.clear();
      for (const std::size_t p : missing) balls.push_back({unit.probes[p], reach});
      detail::find_cloud_sites(*geometry, unit.lattice, balls, cloud);
      for (std::size_t m = 0; m < missing.size(); ++m)
        detail::stretches_within(unit.lattice, cloud, unit.probes[missing[m]], reach, stretches[m]);
      for (int r = 0; r < realizations; ++r) {
        const detail::DisorderDraw draw{unit.sigma, s.particles.disorder.seed,
                                        static_cast<std::uint64_t>(r)};
        detail::displace_cloud(*geometry, unit.lattice, draw, unit.fields, cloud);
        generated += static_cast<std::int64_t>(cloud.size());
        for (std::size_t m = 0; m < missing.size(); ++m) {
          for (std::size_t c = 0; c < unit.fields.size(); ++c) {
            const detail::VectorSample v =
                detail::fluid_sum(unit.kernel, unit.fields[c], s.op, unit.lattice, cloud, c,
                                  stretches[m], unit.probes[missing[m]]);
            computed[m].values[r][c] = v.value;
            if (c == 0) {
              points[m] += static_cast<Scalar>(v.points);
              runs[m] += static_cast<Scalar>(v.runs);
            }
          }
        }
      }
    });
    counters.particles_generated += generated;
    // One realization serves every probe: its time is shared among them.
    for (std::size_t m = 0; m < missing.size(); ++m) {
      Discrete& d = computed[m];
      d.points = points[m] / realizations;
      d.runs = runs[m] / realizations;
      d.seconds = t.seconds / static_cast<Scalar>(missing.size());
      d.repetitions = t.repetitions;
      d.computed = true;
      *fluid_found[missing[m]].entry = std::move(d);
      ++counters.fluid_discrete;
    }
  }

  /// 4. The boundary sum of probe p.
  Found boundary_term(const Scene& s, std::size_t p) {
    const auto [it, inserted] = at[p]->boundary.try_emplace(boundary_key(s));
    entries += inserted;
    Discrete& entry = it->second;
    if (entry.computed) {
      ++counters.cache_hits;
      return {&entry, true};
    }
    entry = timed_term([&](std::size_t c) {
      return detail::boundary_sum(unit.kernel, unit.fields[c], s.op, *geometry, unit.faces,
                                  unit.probes[p]);
    });
    counters.faces_generated += static_cast<std::int64_t>(entry.points);
    ++counters.boundary_discrete;
    return {&entry, false};
  }

  /// 5. The result of probe p from its terms.
  ProbeResult assemble(const Scene& s, std::size_t p, const Reference& ref, Found fluid_found_p,
                       Found boundary_found) {
    const Discrete* fl = fluid_found_p.entry;
    const Discrete* bd = boundary_found.entry;
    const bool divergence = std::holds_alternative<Divergence>(s.quantity);
    const Vec3 direction = divergence ? Vec3::UnitX() : std::get<Gradient>(s.quantity).direction;
    const Scalar R = unit.R, g = ref.wall.gamma;
    // The reported scalar of a term: the gradient's component along the direction, or the
    // divergence; in physical units (a unit term over R).
    auto scalar = [&](const PerField& v) {
      return (divergence ? v[0].x() + v[1].y() : v[0].dot(direction)) / R;
    };
    ProbeResult out;
    const Vec3& x = unit.probes[p];
    if (const auto* n = std::get_if<NormalProbes>(&s.probes)) {
      out.d_over_R = n->d_over_R[p];
      out.position = Vec3(n->d_over_R[p] * R, 0.0, 0.0);
    } else {
      out.d_over_R = std::abs(geometry->signed_distance(x));
      out.position = std::get<PointProbes>(s.probes).points[p];
    }
    out.gamma = g;
    out.exact_gradient = scalar(ref.exact_gradient);
    if (ref.fluid) {
      out.fluid.exact = scalar(*ref.fluid) / g;
      out.fluid.exact_error_estimate = ref.fluid_error / R / g;
    }
    if (ref.boundary) {
      out.boundary.exact = scalar(*ref.boundary) / g;
      out.boundary.exact_error_estimate = ref.boundary_error / R / g;
    }
    if (fl) {
      CompensatedSum<Scalar> mean;
      for (const PerField& v : fl->values) mean.add(scalar(v) / g);
      out.fluid.discrete = mean.value() / static_cast<Scalar>(fl->values.size());
      out.cost.particles = std::llround(fl->points);
      out.cost.runs = std::llround(fl->runs);
      out.cost.fluid_seconds = fl->seconds;
      out.cost.timing_repetitions = fl->repetitions;
      out.cost.fluid_reused = fluid_found_p.reused;
      out.cost.realizations = static_cast<int>(fl->values.size());
    }
    if (bd) {
      out.boundary.discrete = scalar(bd->values[0]) / g;
      out.cost.faces = std::llround(bd->points);
      out.cost.boundary_seconds = bd->seconds;
      out.cost.boundary_reused = boundary_found.reused;
    }
    // The errors: a value for one realization, statistics for several.
    auto over_realizations = [&](auto&& error_of) {
      samples.clear();
      for (const PerField& v : fl->values) samples.push_back(error_of(scalar(v) / g));
      return detail::statistics(samples);
    };
    const auto& want = s.outputs;
    if (want.E_dx && fl && out.fluid.exact) {
      const Scalar F = *out.fluid.exact, error = *out.fluid.exact_error_estimate;
      out.E_dx = over_realizations([&](Scalar v) { return detail::relative_error(F, error, v); });
    }
    if (want.E_dl && bd && out.boundary.exact)
      out.E_dl =
          ErrorValue{detail::relative_error(*out.boundary.exact, *out.boundary.exact_error_estimate,
                                            *out.boundary.discrete),
                     {}};
    if (want.E_discr && fl && bd && out.fluid.exact && out.boundary.exact) {
      const Scalar F = *out.fluid.exact, B = *out.boundary.exact, Bd = *out.boundary.discrete;
      out.E_discr =
          over_realizations([&](Scalar v) -> std::optional<Scalar> { return (F + B) - (v + Bd); });
    }
    // The smoothed gradient integrated directly, not as F + B: those two are of size |phi|/R
    // and cancel, which would put their round-off into E_smooth. An affine field is smoothed
    // exactly.
    if (want.E_smooth && ref.smoothed)
      out.E_smooth =
          ErrorValue{ref.affine ? 0.0 : out.exact_gradient - scalar(*ref.smoothed) / g, {}};
    if (!divergence) out.vectors = vectors(ref, fl, bd);
    return out;
  }

  GradientVectors vectors(const Reference& ref, const Discrete* fl, const Discrete* bd) const {
    const Scalar R = unit.R, g = ref.wall.gamma;
    GradientVectors v;
    v.exact_gradient = ref.exact_gradient[0] / R;
    if (ref.fluid) v.fluid.exact = (*ref.fluid)[0] / R / g;
    if (ref.boundary) v.boundary.exact = (*ref.boundary)[0] / R / g;
    if (fl) {
      CompensatedSum<Vec3> mean;
      for (const PerField& f : fl->values) mean.add(f[0] / R / g);
      v.fluid.discrete = mean.value() / static_cast<Scalar>(fl->values.size());
    }
    if (bd) v.boundary.discrete = bd->values[0][0] / R / g;
    return v;
  }

  SceneResult evaluate(const Scene& s) {
    prepare(s);
    fill_unit_scene(s, unit);
    keys.resize(unit.probes.size());
    at.resize(unit.probes.size());
    for (std::size_t p = 0; p < keys.size(); ++p) {
      set_probe_key(s, unit, unit.probes[p], keys[p]);
      const auto [it, inserted] = terms.try_emplace(keys[p]);
      entries += inserted;
      at[p] = &it->second;
    }
    const auto& want = s.outputs;
    if (want.needs_fluid_discrete()) {
      fluid_terms(s);
    } else {
      fluid_found.assign(keys.size(), {});
    }
    SceneResult result;
    result.probes.reserve(keys.size());
    for (std::size_t p = 0; p < keys.size(); ++p) {
      const Reference& ref = reference(s, p);
      const Found bd = want.needs_boundary_discrete() ? boundary_term(s, p) : Found{};
      result.probes.push_back(assemble(s, p, ref, fluid_found[p], bd));
    }
    if (!options.reuse_terms) forget_terms();
    return result;
  }
};

Evaluator::Evaluator(EvaluatorOptions options) : impl_(std::make_unique<Impl>()) {
  impl_->options = options;
}
Evaluator::~Evaluator() = default;
Evaluator::Evaluator(Evaluator&&) noexcept = default;
Evaluator& Evaluator::operator=(Evaluator&&) noexcept = default;

SceneResult Evaluator::evaluate(const Scene& scene) {
  return impl_->evaluate(scene);
}

const WorkCounters& Evaluator::counters() const {
  return impl_->counters;
}

void Evaluator::clear_cache() {
  impl_->forget_terms();
}

SceneResult evaluate(const Scene& scene, const Limits& limits) {
  EvaluatorOptions options;
  options.reuse_terms = false;
  options.limits = limits;
  Evaluator evaluator(options);
  return evaluator.evaluate(scene);
}

const char* engine_version() {
  return SPHBIM_VERSION;
}

}  // namespace sphbim
