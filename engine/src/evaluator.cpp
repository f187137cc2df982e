#include "sphbim/evaluator.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <unordered_map>

#include "discrete_sums.hpp"
#include "evaluation_support.hpp"
#include "general_evaluator.hpp"
#include "references.hpp"
#include "scene_geometry.hpp"
#include "sphbim/quadrature.hpp"
#include "sphbim/wall.hpp"

namespace sphbim {
namespace {

using detail::relative_error;
using detail::single;
using detail::statistics;
using detail::boundary_key;
using detail::fluid_key;
using detail::TermKey;
using detail::TermKeyHash;
using detail::Timed;
using detail::time_repeated;

/// Kernel, field, operator, wall and the probe: what every term depends on (not the origin:
/// a translated scene is the same scene).
TermKey probe_key(const Scene& s, Scalar d_over_R) {
  TermKey key;
  key.add(s.dimension).add(static_cast<int>(s.kernel.type)).add(s.kernel.R);
  key.add_field(s.field);
  key.add(static_cast<int>(s.op))
      .add(static_cast<int>(s.wall))
      .add(s.origin_along_wall)
      .add(d_over_R);
  return key;
}

struct ReferenceEntry {
  bool initialized = false;  ///< false while (or if) computing it threw
  WallFactor wall;
  Scalar exact_gradient = 0;
  std::optional<detail::ReferenceValue> fluid, boundary;
  std::optional<detail::ReferenceValue> smoothed;  ///< int W grad phi, for E_smooth
};

struct FluidEntry {
  std::vector<Scalar> values;  ///< per realization, not divided by gamma
  Scalar mean_particles = 0;
  Scalar seconds = 0;
  int repetitions = 1;
};

/// A term and whether it came from the cache.
template <class Entry>
struct Found {
  const Entry* entry = nullptr;
  bool reused = false;
};

struct BoundaryEntry {
  bool computed = false;  ///< false while (or if) computing it threw
  Scalar value = 0;
  std::int64_t points = 0;
  Scalar seconds = 0;
};

}  // namespace

struct Evaluator::Impl {
  EvaluatorOptions options;
  WorkCounters counters;
  // Node-based maps: pointers to entries stay valid while others are inserted.
  std::unordered_map<TermKey, ReferenceEntry, TermKeyHash> references;
  std::unordered_map<TermKey, FluidEntry, TermKeyHash> fluid;
  std::unordered_map<TermKey, BoundaryEntry, TermKeyHash> boundary;
  detail::ParticleCloud cloud;  // scratch, reused across realizations and scenes
  std::vector<detail::DiscreteSample> samples;
  std::vector<std::optional<Scalar>> error_samples;
  std::vector<TermKey> keys;
  std::vector<Found<FluidEntry>> fluid_entries;
  std::vector<std::size_t> missing;
  std::vector<FluidEntry*> slots;
  detail::GeneralEvaluator general;  // polygon walls, point probes, directions, divergence

  // Bounded memory for long sweeps: past this many entries, start afresh.
  static constexpr std::size_t kMaxEntries = 1'000'000;

  void forget_all() {
    references.clear();
    fluid.clear();
    boundary.clear();
    general.clear();
  }

  const ReferenceEntry& reference(const Scene& s, const Kernel& kernel, const TermKey& key,
                                  Scalar d_over_R) {
    ReferenceEntry& e = references[key];
    const Scalar d = d_over_R * s.kernel.R;
    if (!e.initialized) {
      e.wall = plane_wall_factor(kernel, d_over_R);
      e.exact_gradient =
          std::visit([&](const auto& f) { return f.gradient(Vec2(d, 0.0)).x(); }, s.field);
      e.initialized = true;
    }
    if (s.outputs.needs_fluid_exact() && !e.fluid) {
      e.fluid = detail::fluid_reference(kernel, s.field, s.op, d);
      ++counters.fluid_exact;
    }
    if (s.outputs.needs_boundary_exact() && !e.boundary) {
      e.boundary = detail::boundary_reference(kernel, s.field, s.op, d);
      ++counters.boundary_exact;
    }
    if (s.outputs.E_smooth && !e.smoothed)
      e.smoothed = detail::smoothed_gradient_reference(kernel, s.field, d);
    return e;
  }

  /// Fluid sums of every probe; those not yet known are computed, a disordered realization
  /// once for all of them.
  /// Fills `entries` (one per probe). Scratch vectors are members: a sweep calls this per
  /// point, and allocation would be most of its cost.
  void fluid_terms(const Scene& s, const Kernel& kernel, const std::vector<TermKey>& probe_keys,
                   std::vector<Found<FluidEntry>>& entries) {
    const auto& probes = s.probes_d_over_R;
    entries.assign(probes.size(), {});
    missing.clear();
    slots.clear();
    for (std::size_t p = 0; p < probes.size(); ++p) {
      FluidEntry& entry = fluid[fluid_key(probe_keys[p], s)];
      const bool reused = !entry.values.empty();  // empty: new, or an earlier attempt threw
      entries[p] = {&entry, reused};
      if (reused) {
        ++counters.cache_hits;
      } else {
        missing.push_back(p);
        slots.push_back(&entry);
      }
    }
    if (missing.empty()) return;
    const auto lattice = detail::lattice_of(s);
    if (!detail::is_disordered(s)) {
      for (std::size_t m = 0; m < missing.size(); ++m) {
        detail::DiscreteSample sample;
        const Timed t = time_repeated(options.timing, [&] {
          sample = detail::fluid_sum_ordered(kernel, s.field, s.op, lattice,
                                             probes[missing[m]] * s.kernel.R);
        });
        *slots[m] = {{sample.value}, static_cast<Scalar>(sample.points), t.seconds, t.repetitions};
        counters.particles_generated += sample.points;
        ++counters.fluid_discrete;
      }
      return;
    }
    std::vector<Scalar> d;
    for (const std::size_t p : missing) d.push_back(probes[p] * s.kernel.R);
    const int realizations = detail::effective_realizations(s);
    const Scalar sigma = detail::sigma_absolute(s);
    const detail::DisorderDraw draw{sigma, s.particles.disorder.seed, 0,
                                    detail::kDisorderReachInSigmas * sigma};
    std::int64_t generated = 0;
    const Timed t = time_repeated(options.timing, [&] {
      generated = 0;
      detail::fluid_sums_disordered(kernel, s.field, s.op, lattice, d, draw, realizations, cloud,
                                    samples, generated);
    });
    counters.particles_generated += generated;
    // One realization serves every probe: its time is shared among them.
    const Scalar seconds = t.seconds / static_cast<Scalar>(missing.size());
    for (std::size_t m = 0; m < missing.size(); ++m) {
      FluidEntry& e = *slots[m];
      e.values.resize(realizations);
      Scalar particles = 0;
      for (int r = 0; r < realizations; ++r) {
        const auto& sample = samples[static_cast<std::size_t>(r) * missing.size() + m];
        e.values[r] = sample.value;
        particles += static_cast<Scalar>(sample.points);
      }
      e.mean_particles = particles / realizations;
      e.seconds = seconds;
      e.repetitions = t.repetitions;
      ++counters.fluid_discrete;
    }
  }

  Found<BoundaryEntry> boundary_term(const Scene& s, const Kernel& kernel, const TermKey& key,
                                     Scalar d_over_R) {
    BoundaryEntry& e = boundary[boundary_key(key, s)];
    if (e.computed) {
      ++counters.cache_hits;
      return {&e, true};
    }
    detail::DiscreteSample sample;
    const Timed t = time_repeated(options.timing, [&] {
      sample =
          detail::boundary_sum(kernel, s.field, s.op, detail::faces_of(s), d_over_R * s.kernel.R);
    });
    e = {true, sample.value, sample.points, t.seconds};
    counters.faces_generated += sample.points;
    ++counters.boundary_discrete;
    return {&e, false};
  }

  /// An error over the realizations: a value for one, statistics for several.
  template <class Fn>
  ErrorValue error_over(const std::vector<Scalar>& fluid_values, Scalar gamma, Fn&& error_of) {
    if (fluid_values.size() == 1) return single(error_of(fluid_values.front() / gamma));
    error_samples.clear();
    for (const Scalar v : fluid_values) error_samples.push_back(error_of(v / gamma));
    return statistics(error_samples);
  }

  ProbeResult assemble(const Scene& s, Scalar d_over_R, const ReferenceEntry& ref,
                       Found<FluidEntry> fluid_found, Found<BoundaryEntry> boundary_found) {
    const FluidEntry* fl = fluid_found.entry;
    const BoundaryEntry* bd = boundary_found.entry;
    ProbeResult out;
    out.d_over_R = d_over_R;
    out.position = Vec2(d_over_R * s.kernel.R, 0.0);
    out.gamma = ref.wall.gamma;
    out.exact_gradient = ref.exact_gradient;
    const Scalar g = ref.wall.gamma;
    if (ref.fluid)
      out.fluid = {ref.fluid->value / g, 0, true, false, ref.fluid->error_estimate / g};
    if (ref.boundary)
      out.boundary = {ref.boundary->value / g, 0, true, false, ref.boundary->error_estimate / g};
    if (fl) {
      CompensatedSum<Scalar> mean;
      for (const Scalar v : fl->values) mean.add(v / g);
      out.fluid.discrete = mean.value() / static_cast<Scalar>(fl->values.size());
      out.fluid.has_discrete = true;
      out.cost.particles = std::llround(fl->mean_particles);
      out.cost.fluid_seconds = fl->seconds;
      out.cost.timing_repetitions = fl->repetitions;
      out.cost.fluid_reused = fluid_found.reused;
      out.cost.realizations = static_cast<int>(fl->values.size());
    }
    if (bd) {
      out.boundary.discrete = bd->value / g;
      out.boundary.has_discrete = true;
      out.cost.faces = bd->points;
      out.cost.boundary_seconds = bd->seconds;
      out.cost.boundary_reused = boundary_found.reused;
    }
    const auto& want = s.outputs;
    const Scalar F = out.fluid.exact, B = out.boundary.exact;
    if (want.E_dx && fl && ref.fluid)
      out.E_dx = error_over(fl->values, g, [&](Scalar v) { return relative_error(F, v); });
    if (want.E_dl && bd && ref.boundary)
      out.E_dl = single(relative_error(B, out.boundary.discrete));
    if (want.E_discr && fl && bd && ref.fluid && ref.boundary) {
      const Scalar Bd = out.boundary.discrete;
      out.E_discr = error_over(
          fl->values, g, [&](Scalar v) -> std::optional<Scalar> { return (F + B) - (v + Bd); });
    }
    // The smoothed gradient integrated directly, not as F + B: those two are of size |phi|/R
    // and cancel, which would put their round-off into E_smooth.
    if (want.E_smooth && ref.smoothed)
      out.E_smooth = single(ref.exact_gradient - ref.smoothed->value / g);
    return out;
  }

  SceneResult evaluate(const Scene& scene) {
    // 1. Refuse bad scenes before any work.
    validate(scene, options.limits);
    if (references.size() + fluid.size() + boundary.size() > kMaxEntries) forget_all();
    const Kernel kernel = detail::kernel_of(scene);
    if (detail::uses_general_path(scene)) {
      SceneResult result = general.evaluate(scene, kernel, options.timing, counters);
      if (!options.reuse_terms) forget_all();
      return result;
    }
    const auto& want = scene.outputs;
    keys.clear();
    for (const Scalar d : scene.probes_d_over_R) keys.push_back(probe_key(scene, d));
    // 2. The discrete fluid terms (all probes at once: they share a disordered realization).
    fluid_entries.assign(keys.size(), {});
    if (want.needs_fluid_discrete()) fluid_terms(scene, kernel, keys, fluid_entries);
    // 3. References, boundary sums and the errors, probe by probe.
    SceneResult result;
    result.probes.reserve(keys.size());
    for (std::size_t p = 0; p < keys.size(); ++p) {
      const Scalar d_over_R = scene.probes_d_over_R[p];
      const ReferenceEntry& ref = reference(scene, kernel, keys[p], d_over_R);
      const Found<BoundaryEntry> bd = want.needs_boundary_discrete()
                                          ? boundary_term(scene, kernel, keys[p], d_over_R)
                                          : Found<BoundaryEntry>{};
      result.probes.push_back(assemble(scene, d_over_R, ref, fluid_entries[p], bd));
    }
    if (!options.reuse_terms) forget_all();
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
  impl_->forget_all();
}

SceneResult evaluate(const Scene& scene, const Limits& limits) {
  Evaluator evaluator({false, limits, {}});
  return evaluator.evaluate(scene);
}

const char* engine_version() {
  return SPHBIM_VERSION;
}

}  // namespace sphbim
