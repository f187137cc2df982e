#include "sphbim/evaluator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>
#include <unordered_map>

#include "geometry/wall_geometry.hpp"
#include "numerics/disorder.hpp"
#include "numerics/quadrature.hpp"
#include "numerics/references.hpp"
#include "numerics/sums.hpp"
#include "pipeline/scene_checks.hpp"
#include "pipeline/statistics.hpp"
#include "pipeline/task_team.hpp"
#include "pipeline/term_key.hpp"
#include "pipeline/timing.hpp"

namespace sphbim {
namespace {

using detail::ProbeKey;
using detail::SumKey;
using detail::TermKeyHash;

/// Per field of the quantity, a vector in units of R: the gradient's one field, or the
/// divergence's two or three components (its value is du_x/dx + du_y/dy [+ du_z/dz], the x part
/// of the first gradient plus the y part of the second [plus the z part of the third], in every
/// term alike: the operator is linear in the field).
using PerField = std::array<Vec3, 3>;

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
    if (s.dimension == 3) u.fields.push_back(detail::field_in_units_of(d.field.z, u.R));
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

/// Where a shared part of the cache stands. A part is computed by the scene that claimed it
/// first (pending until it is published as done); a later scene that needs it waits for it. A
/// part whose computation threw goes back to empty, and the next scene to claim it computes it.
enum class State : unsigned char { empty, pending, done };

/// Which parts of a probe's references: computed by a scene (its claim), or read by it.
struct ReferenceParts {
  bool init = false;  ///< the wall factor, exact gradient and affinity
  bool fluid = false, boundary = false, smoothed = false;
  bool any() const { return init || fluid || boundary || smoothed; }
};

struct Reference {
  State init = State::empty, fluid_state = State::empty, boundary_state = State::empty,
        smoothed_state = State::empty;
  detail::WallFactorAt wall;
  PerField exact_gradient{};
  std::optional<PerField> fluid, boundary, smoothed;
  Scalar fluid_error = 0, boundary_error = 0;  ///< estimates, summed over the fields
  bool affine = false;                         ///< every field affine: no smoothing error
};

struct Discrete {
  State state = State::empty;
  std::vector<PerField> values;  ///< per realization of the disorder (one when ordered)
  Scalar points = 0;             ///< mean over the realizations
  Scalar runs = 0;               ///< SIMD loops of the sum, mean over the realizations
  Scalar seconds = 0;
  int repetitions = 1;
};

/// A term of a scene: whether it came from the cache, or this scene computes it.
struct Found {
  Discrete* entry = nullptr;
  bool reused = false;
  bool owned = false;
};

/// Everything known at one probe key: its references, and its discrete terms by what they add
/// to the key. A cached point of a sweep hashes its probe once, then two keys of a few words.
struct ProbeTerms {
  Reference reference;
  std::unordered_map<SumKey, Discrete, TermKeyHash> fluid;
  std::unordered_map<SumKey, Discrete, TermKeyHash> boundary;
};

/// The terms of one wall, until they are forgotten. Node-based maps: pointers to entries stay
/// valid while others are inserted, and a scene keeps the generation it claimed in alive while
/// a new one replaces it.
struct Generation {
  std::unordered_map<ProbeKey, ProbeTerms, TermKeyHash> terms;
  std::size_t entries = 0;  ///< probe keys and discrete terms in `terms`
};

/// What one scene in flight uses: its own geometry (a geometry keeps scratch of its own, so
/// scenes evaluated at the same time never share one), its terms, and scratch reused across
/// scenes (a sweep evaluates point after point, and allocation would be most of its cost).
struct Workspace {
  std::unique_ptr<detail::WallGeometry> geometry;
  std::optional<detail::WallIdentity> wall;
  UnitScene unit;
  std::vector<ProbeKey> keys;
  std::vector<ProbeTerms*> at;  ///< the terms of each probe of the scene
  std::vector<Found> fluid_found, boundary_found;
  std::vector<ReferenceParts> ref_own, ref_use;
  std::vector<std::size_t> missing;        ///< the probes whose fluid term this scene computes
  std::vector<std::size_t> largest_first;  ///< `missing` as the team takes it
  std::vector<detail::Ball> balls;
  detail::ParticleCloud cloud;
  std::vector<detail::ParticleCloud> member_clouds;          ///< of the team's other members
  std::vector<std::vector<detail::Stretch>> stretches;       ///< per probe of a disordered sum
  std::vector<Scalar> realization_points, realization_runs;  ///< per (realization, probe)
  std::vector<std::int64_t> realization_sizes;
  std::vector<std::optional<Scalar>> samples;
  detail::RunSplit split;
  struct MemberGeometry {
    std::unique_ptr<detail::WallGeometry> geometry;
    std::optional<detail::WallIdentity> wall;
  };
  std::vector<MemberGeometry> member_geometries;  ///< of the team's other members
};

}  // namespace

/// A scene's claim: the generation it reads, its workspace, and what it computes.
struct Evaluator::Claim::Plan {
  Evaluator::Impl* impl = nullptr;
  const Scene* scene = nullptr;
  std::shared_ptr<Generation> generation;
  std::unique_ptr<Workspace> workspace;
  bool finished = false;
  ~Plan();
};

// Sharing the cache between scenes evaluated at the same time. A claim, taken under one lock in
// the order the scenes would be evaluated one after another, decides everything a sequential
// evaluator would: which terms are found in the cache (cache_hits, the *_reused flags) and
// which this scene computes; the computing then runs without the lock, and a scene that needs
// a term another scene claimed first waits for that term. So "discrete terms computed" and
// every reported value are those of a sequential run, whatever the threads. (Partitioning the
// points by the term they share cannot do this: a point shares its fluid term with one set of
// points and its boundary term with another, and each partition would compute the other term
// again.) A scene only waits for scenes claimed before it, which are already being evaluated:
// waits cannot go round in a circle.
struct Evaluator::Impl {
  EvaluatorOptions options;
  std::mutex mutex;  ///< guards everything below but the team, and every State
  std::condition_variable published;
  WorkCounters counters;
  std::optional<detail::WallIdentity> wall;  ///< the wall the current generation belongs to
  std::shared_ptr<Generation> generation = std::make_shared<Generation>();
  std::vector<std::unique_ptr<Workspace>> idle;  ///< workspaces of finished scenes
  // One evaluation at a time splits its sums over the team; the others sum alone, with the
  // same bits.
  std::unique_ptr<detail::TaskTeam> team;
  std::mutex team_mutex;

  // Bounded memory for long sweeps: past this many entries, start afresh.
  static constexpr std::size_t kMaxEntries = 1'000'000;

  void forget_terms() { generation = std::make_shared<Generation>(); }

  // --- the claim, under the lock ---------------------------------------------------------------

  /// 1. The scene's wall, validated once while scenes keep it, and the scene's other values.
  void prepare(const Scene& s, Workspace& ws) {
    detail::check_values(s, options.limits);
    if (!ws.wall || !ws.wall->same_as(s)) {
      ws.wall.reset();
      ws.geometry = detail::make_geometry(s, options.plane_as_polygon);
      ws.wall = detail::WallIdentity::of(s);
    }
    if (!wall || !wall->same_as(s)) {
      forget_terms();
      wall = detail::WallIdentity::of(s);
    }
    detail::check_against_geometry(s, *ws.geometry, options.limits);
    if (generation->entries > kMaxEntries) forget_terms();
  }

  /// Finds the term of `key` in `map`: reused when claimed before, else claimed here.
  Found claim_term(std::unordered_map<SumKey, Discrete, TermKeyHash>& map, const SumKey& key) {
    const auto [it, inserted] = map.try_emplace(key);
    generation->entries += inserted;
    Discrete& entry = it->second;
    if (entry.state != State::empty) {
      ++counters.cache_hits;
      return {&entry, true, false};
    }
    entry.state = State::pending;
    return {&entry, false, true};
  }

  /// The parts of probe p's references the scene computes (claimed here) and reads.
  void claim_reference(const Scene& s, Workspace& ws, std::size_t p) {
    Reference& ref = ws.at[p]->reference;
    ReferenceParts& own = ws.ref_own[p];
    own = {};
    auto claim_part = [](State& state, bool wanted, bool& mine) {
      if (wanted && state == State::empty) {
        state = State::pending;
        mine = true;
      }
      return state != State::empty;
    };
    const auto& want = s.outputs;
    ReferenceParts& use = ws.ref_use[p];
    use.init = claim_part(ref.init, true, own.init);
    use.fluid = claim_part(ref.fluid_state, want.needs_fluid_exact(), own.fluid);
    use.boundary = claim_part(ref.boundary_state, want.needs_boundary_exact(), own.boundary);
    use.smoothed = claim_part(ref.smoothed_state, want.E_smooth, own.smoothed);
  }

  std::unique_ptr<Workspace> take_workspace() {
    if (idle.empty()) return std::make_unique<Workspace>();
    std::unique_ptr<Workspace> ws = std::move(idle.back());
    idle.pop_back();
    return ws;
  }

  void claim(const Scene& s, Claim::Plan& plan) {
    const std::lock_guard lock(mutex);
    plan.workspace = take_workspace();
    Workspace& ws = *plan.workspace;
    prepare(s, ws);
    plan.generation = generation;
    fill_unit_scene(s, ws.unit);
    const std::size_t probes = ws.unit.probes.size();
    ws.keys.resize(probes);
    ws.at.resize(probes);
    ws.ref_own.resize(probes);
    ws.ref_use.resize(probes);
    ws.fluid_found.assign(probes, {});
    ws.boundary_found.assign(probes, {});
    ws.missing.clear();
    for (std::size_t p = 0; p < probes; ++p) {
      set_probe_key(s, ws.unit, ws.unit.probes[p], ws.keys[p]);
      const auto [it, inserted] = generation->terms.try_emplace(ws.keys[p]);
      generation->entries += inserted;
      ws.at[p] = &it->second;
    }
    const auto& want = s.outputs;
    if (want.needs_fluid_discrete()) {
      const SumKey key = fluid_key(s, ws.unit);
      for (std::size_t p = 0; p < probes; ++p) {
        ws.fluid_found[p] = claim_term(ws.at[p]->fluid, key);
        if (ws.fluid_found[p].owned) ws.missing.push_back(p);
      }
    }
    for (std::size_t p = 0; p < probes; ++p) {
      claim_reference(s, ws, p);
      if (want.needs_boundary_discrete())
        ws.boundary_found[p] = claim_term(ws.at[p]->boundary, boundary_key(s));
    }
    if (!options.reuse_terms) forget_terms();
  }

  // --- publishing and waiting ------------------------------------------------------------------

  /// Marks parts computed (done) or, after a failure, free to be claimed again (empty).
  template <class Mark>
  void publish(Mark&& mark) {
    {
      const std::lock_guard lock(mutex);
      mark();
    }
    published.notify_all();
  }

  /// Waits until `state` is no longer pending; throws if its computation failed.
  void await(std::unique_lock<std::mutex>& lock, const State& state) {
    published.wait(lock, [&] { return state != State::pending; });
    if (state != State::done)
      throw NumericalError("a term this scene shares with an earlier scene could not be computed");
  }

  /// What a scene still owns when it fails: every part it claimed and did not publish.
  void release(Workspace& ws) {
    publish([&] {
      for (std::size_t p = 0; p < ws.at.size(); ++p) {
        for (Found* f : {&ws.fluid_found[p], &ws.boundary_found[p]})
          if (f->owned && f->entry->state == State::pending) f->entry->state = State::empty;
        Reference& ref = ws.at[p]->reference;
        const ReferenceParts& own = ws.ref_own[p];
        if (own.init && ref.init == State::pending) ref.init = State::empty;
        if (own.fluid && ref.fluid_state == State::pending) ref.fluid_state = State::empty;
        if (own.boundary && ref.boundary_state == State::pending) ref.boundary_state = State::empty;
        if (own.smoothed && ref.smoothed_state == State::pending) ref.smoothed_state = State::empty;
        // Released once: a later claim may own these parts now.
        ws.fluid_found[p].owned = ws.boundary_found[p].owned = false;
        ws.ref_own[p] = {};
      }
      ws.missing.clear();
    });
  }

  // --- the computing, without the lock ---------------------------------------------------------

  /// 2. The references of probe p this scene claimed.
  void reference(const Scene& s, Workspace& ws, std::size_t p) {
    const ReferenceParts& own = ws.ref_own[p];
    if (!own.any()) return;
    Reference& ref = ws.at[p]->reference;
    const UnitScene& unit = ws.unit;
    const Vec3& x = unit.probes[p];
    if (own.init) {
      ref.wall = ws.geometry->wall_factor(unit.kernel, x);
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
      publish([&] { ref.init = State::done; });
    }
    detail::ReferenceRequest request;
    request.fluid = own.fluid;
    request.boundary = own.boundary;
    request.smoothed = own.smoothed;
    if (!request.fluid && !request.boundary && !request.smoothed) return;
    {
      // The references need the wall factor, which an earlier scene may be computing.
      std::unique_lock lock(mutex);
      await(lock, ref.init);
    }
    std::array<detail::ReferenceSet, std::tuple_size_v<PerField>> sets;
    ws.geometry->references(unit.kernel, unit.fields, s.op, x, request, ref.wall.gamma,
                            std::span(sets).first(unit.fields.size()));
    PerField fluid_values{}, boundary_values{}, smoothed_values{};
    Scalar fluid_error = 0, boundary_error = 0;
    for (std::size_t c = 0; c < unit.fields.size(); ++c) {
      const detail::ReferenceSet& r = sets[c];
      if (r.fluid) fluid_values[c] = r.fluid->value, fluid_error += r.fluid->error_estimate;
      if (r.boundary)
        boundary_values[c] = r.boundary->value, boundary_error += r.boundary->error_estimate;
      if (r.smoothed) smoothed_values[c] = r.smoothed->value;
    }
    if (request.fluid) {
      ref.fluid = fluid_values;
      ref.fluid_error = fluid_error;
    }
    if (request.boundary) {
      ref.boundary = boundary_values;
      ref.boundary_error = boundary_error;
    }
    if (request.smoothed) ref.smoothed = smoothed_values;
    publish([&] {
      if (request.fluid) ref.fluid_state = State::done, ++counters.fluid_exact;
      if (request.boundary) ref.boundary_state = State::done, ++counters.boundary_exact;
      if (request.smoothed) ref.smoothed_state = State::done;
    });
  }

  /// 3. The fluid sums this scene claimed; a disordered realization once for all of them.
  void fluid_terms(const Scene& s, Workspace& ws) {
    if (ws.missing.empty()) return;
    if (ws.unit.sigma > 0.0) {
      disordered_terms(s, ws);
      return;
    }
    const UnitScene& unit = ws.unit;
    if (ws.split.team && ws.missing.size() > 1) {
      ordered_terms_over_team(s, ws);
      return;
    }
    for (const std::size_t p : ws.missing) {
      Discrete& entry = *ws.fluid_found[p].entry;
      // The sites are generated inside the timed work: they are part of the sum's cost.
      Discrete d = timed_term(unit, [&](std::size_t c) {
        return detail::fluid_sum(unit.kernel, unit.fields[c], s.op, *ws.geometry, unit.lattice,
                                 unit.probes[p], &ws.split);
      });
      store(entry, std::move(d));
      publish([&] {
        entry.state = State::done;
        counters.particles_generated += static_cast<std::int64_t>(entry.points);
        ++counters.fluid_discrete;
      });
    }
  }

  /// Several probes' ordered sums at once, one probe per task, each streamed as one thread
  /// streams it (the same bits), each member through a geometry of its own (a geometry keeps
  /// scratch). Each probe's time is measured while the others run.
  ///
  /// The largest sums are taken first, so that the members end together rather than one of
  /// them waiting on the last, largest probe (eight probes of a 3D plane at d = 0 ... 0.7 R
  /// differ in cost by 1.9x). A probe's sum grows with its distance from the wall, the depth
  /// of its support in the fluid: that orders them, and only the order depends on it.
  void ordered_terms_over_team(const Scene& s, Workspace& ws) {
    const UnitScene& unit = ws.unit;
    detail::TaskTeam& members = *ws.split.team;
    make_member_geometries(s, ws, members);
    ws.largest_first = ws.missing;
    std::stable_sort(ws.largest_first.begin(), ws.largest_first.end(),
                     [&](std::size_t a, std::size_t b) {
                       return std::min<Scalar>(ws.geometry->signed_distance(unit.probes[a]), 1) >
                              std::min<Scalar>(ws.geometry->signed_distance(unit.probes[b]), 1);
                     });
    members.run(ws.largest_first.size(), [&](std::size_t m, int member) {
      const detail::WallGeometry& geometry = geometry_of(ws, member);
      const std::size_t p = ws.largest_first[m];
      store(*ws.fluid_found[p].entry, timed_term(unit, [&](std::size_t c) {
        return detail::fluid_sum(unit.kernel, unit.fields[c], s.op, geometry, unit.lattice,
                                 unit.probes[p]);
      }));
    });
    publish([&] {
      for (const std::size_t p : ws.missing) {
        Discrete& entry = *ws.fluid_found[p].entry;
        entry.state = State::done;
        counters.particles_generated += static_cast<std::int64_t>(entry.points);
        ++counters.fluid_discrete;
      }
    });
  }

  /// A geometry for each other member of the team, made before the team runs: a geometry keeps
  /// scratch, so each member queries its own.
  void make_member_geometries(const Scene& s, Workspace& ws, const detail::TaskTeam& members) {
    ws.member_geometries.resize(static_cast<std::size_t>(members.size() - 1));
    for (auto& g : ws.member_geometries) {
      if (!g.wall || !g.wall->same_as(s)) {
        g.wall.reset();
        g.geometry = detail::make_geometry(s, options.plane_as_polygon);
        g.wall = detail::WallIdentity::of(s);
      }
    }
  }
  static const detail::WallGeometry& geometry_of(const Workspace& ws, int member) {
    return member == 0 ? *ws.geometry
                       : *ws.member_geometries[static_cast<std::size_t>(member - 1)].geometry;
  }

  /// A computed term into its entry, all but the state: other scenes read that under the lock.
  static void store(Discrete& entry, Discrete&& d) {
    entry.values = std::move(d.values);
    entry.points = d.points;
    entry.runs = d.runs;
    entry.seconds = d.seconds;
    entry.repetitions = d.repetitions;
  }

  /// An ordered discrete term of every field, timed as TimingOptions asks: `sum(c)` gives field
  /// c's sample.
  template <class Sum>
  Discrete timed_term(const UnitScene& unit, Sum&& sum) {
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
    return d;
  }

  /// One realization r into its own slots, with member `member`'s cloud and geometry: the
  /// team's members draw different realizations at once (a mesh's contains() keeps scratch).
  void realization(const Scene& s, Workspace& ws, std::vector<Discrete>& computed, int r,
                   int member) {
    const UnitScene& unit = ws.unit;
    detail::ParticleCloud& cloud =
        member == 0 ? ws.cloud : ws.member_clouds[static_cast<std::size_t>(member - 1)];
    const detail::DisorderDraw draw{unit.sigma, s.particles.disorder.seed,
                                    static_cast<std::uint64_t>(r)};
    detail::displace_cloud(geometry_of(ws, member), unit.lattice, draw, unit.fields, cloud);
    ws.realization_sizes[static_cast<std::size_t>(r)] = static_cast<std::int64_t>(cloud.size());
    const std::size_t missing = ws.missing.size();
    for (std::size_t m = 0; m < missing; ++m) {
      for (std::size_t c = 0; c < unit.fields.size(); ++c) {
        const detail::VectorSample v =
            detail::fluid_sum(unit.kernel, unit.fields[c], s.op, unit.lattice, cloud, c,
                              ws.stretches[m], unit.probes[ws.missing[m]]);
        computed[m].values[static_cast<std::size_t>(r)][c] = v.value;
        if (c == 0) {
          const std::size_t slot = static_cast<std::size_t>(r) * missing + m;
          ws.realization_points[slot] = static_cast<Scalar>(v.points);
          ws.realization_runs[slot] = static_cast<Scalar>(v.runs);
        }
      }
    }
  }

  void disordered_terms(const Scene& s, Workspace& ws) {
    const UnitScene& unit = ws.unit;
    const Scalar reach = 1.0 + detail::kDisorderReachInSigmas * unit.sigma;
    const int realizations = unit.realizations;
    const std::size_t missing = ws.missing.size();
    std::vector<Discrete> computed(missing);
    for (Discrete& d : computed) d.values.assign(static_cast<std::size_t>(realizations), {});
    std::vector<Scalar> points(missing, 0.0), runs(missing, 0.0);
    ws.stretches.resize(missing);
    ws.realization_points.resize(static_cast<std::size_t>(realizations) * missing);
    ws.realization_runs.resize(ws.realization_points.size());
    ws.realization_sizes.resize(static_cast<std::size_t>(realizations));
    detail::TaskTeam* const split_team = ws.split.team;
    if (split_team) {
      ws.member_clouds.resize(static_cast<std::size_t>(split_team->size() - 1));
      make_member_geometries(s, ws, *split_team);
    }
    std::int64_t generated = 0;
    const detail::Timed t = detail::time_repeated(options.timing, [&] {
      generated = 0;
      std::fill(points.begin(), points.end(), 0.0);
      std::fill(runs.begin(), runs.end(), 0.0);
      // The sites, and which of them each probe sums, are the same for every realization.
      ws.balls.clear();
      for (const std::size_t p : ws.missing) ws.balls.push_back({unit.probes[p], reach});
      detail::find_cloud_sites(*ws.geometry, unit.lattice, ws.balls, ws.cloud);
      for (std::size_t m = 0; m < missing; ++m)
        detail::stretches_within(unit.lattice, ws.cloud, unit.probes[ws.missing[m]], reach,
                                 ws.stretches[m]);
      // Each realization is a task writing its own slots, on a member's copy of the sites;
      // the counts are then added in realization order, as one thread would.
      if (split_team && realizations > 1) {
        for (detail::ParticleCloud& c : ws.member_clouds) c = ws.cloud;
        split_team->run(static_cast<std::size_t>(realizations), [&](std::size_t r, int member) {
          realization(s, ws, computed, static_cast<int>(r), member);
        });
      } else {
        for (int r = 0; r < realizations; ++r) realization(s, ws, computed, r, 0);
      }
      for (std::size_t r = 0; r < static_cast<std::size_t>(realizations); ++r) {
        generated += ws.realization_sizes[r];
        for (std::size_t m = 0; m < missing; ++m) {
          points[m] += ws.realization_points[r * missing + m];
          runs[m] += ws.realization_runs[r * missing + m];
        }
      }
    });
    // One realization serves every probe: its time is shared among them.
    for (std::size_t m = 0; m < missing; ++m) {
      Discrete& d = computed[m];
      d.points = points[m] / realizations;
      d.runs = runs[m] / realizations;
      d.seconds = t.seconds / static_cast<Scalar>(missing);
      d.repetitions = t.repetitions;
      store(*ws.fluid_found[ws.missing[m]].entry, std::move(d));
    }
    publish([&] {
      counters.particles_generated += generated;
      for (const std::size_t p : ws.missing) {
        ws.fluid_found[p].entry->state = State::done;
        ++counters.fluid_discrete;
      }
    });
  }

  /// 4. The boundary sum of probe p, if this scene claimed it.
  void boundary_term(const Scene& s, Workspace& ws, std::size_t p) {
    if (!ws.boundary_found[p].owned) return;
    const UnitScene& unit = ws.unit;
    Discrete& entry = *ws.boundary_found[p].entry;
    Discrete d = timed_term(unit, [&](std::size_t c) {
      return detail::boundary_sum(unit.kernel, unit.fields[c], s.op, *ws.geometry, unit.faces,
                                  unit.probes[p]);
    });
    store(entry, std::move(d));
    publish([&] {
      entry.state = State::done;
      counters.faces_generated += static_cast<std::int64_t>(entry.points);
      ++counters.boundary_discrete;
    });
  }

  /// Waits for every part probe p reads that earlier scenes claimed.
  void await_probe(const Workspace& ws, std::size_t p) {
    std::unique_lock lock(mutex);
    const Reference& ref = ws.at[p]->reference;
    const ReferenceParts& use = ws.ref_use[p];
    await(lock, ref.init);
    if (use.fluid) await(lock, ref.fluid_state);
    if (use.boundary) await(lock, ref.boundary_state);
    if (use.smoothed) await(lock, ref.smoothed_state);
    for (const Found* f : {&ws.fluid_found[p], &ws.boundary_found[p]})
      if (f->entry) await(lock, f->entry->state);
  }

  /// Computes what the claim owns, waits for what it shares, and assembles the result.
  SceneResult finish(Claim::Plan& plan) {
    const Scene& s = *plan.scene;
    Workspace& ws = *plan.workspace;
    // The team, if no other scene is using it: with it or without, the same bits.
    std::unique_lock team_lock(team_mutex, std::defer_lock);
    ws.split.team = team && team_lock.try_lock() ? team.get() : nullptr;
    try {
      // The references first: the probes' references are shared by every point of a sweep, so
      // the scenes after this one wait for them, and not for this scene's own sums too.
      for (std::size_t p = 0; p < ws.at.size(); ++p) reference(s, ws, p);
      fluid_terms(s, ws);
      for (std::size_t p = 0; p < ws.at.size(); ++p) boundary_term(s, ws, p);
    } catch (...) {
      release(ws);
      throw;
    }
    ws.split.team = nullptr;
    if (team_lock.owns_lock()) team_lock.unlock();
    SceneResult result;
    result.probes.reserve(ws.at.size());
    for (std::size_t p = 0; p < ws.at.size(); ++p) {
      await_probe(ws, p);
      result.probes.push_back(assemble(ws, *ws.geometry, s, p, ws.at[p]->reference, ws.ref_use[p],
                                       ws.fluid_found[p], ws.boundary_found[p]));
    }
    plan.finished = true;
    return result;
  }

  /// A claim ended, finished or not: what it still owns is released, its workspace kept.
  void end(Claim::Plan& plan) {
    if (!plan.workspace) return;
    if (!plan.finished) release(*plan.workspace);
    const std::lock_guard lock(mutex);
    idle.push_back(std::move(plan.workspace));
  }

  /// 5. The result of probe p from its terms.
  static ProbeResult assemble(Workspace& ws, const detail::WallGeometry& geometry, const Scene& s,
                              std::size_t p, const Reference& ref, const ReferenceParts& use,
                              Found fluid_found_p, Found boundary_found) {
    const UnitScene& unit = ws.unit;
    const Discrete* fl = fluid_found_p.entry;
    const Discrete* bd = boundary_found.entry;
    const bool divergence = std::holds_alternative<Divergence>(s.quantity);
    const Vec3 direction = divergence ? Vec3::UnitX() : std::get<Gradient>(s.quantity).direction;
    const Scalar R = unit.R, g = ref.wall.gamma;
    // The reported scalar of a term: the gradient's component along the direction, or the
    // divergence; in physical units (a unit term over R).
    const std::size_t components = unit.fields.size();
    auto scalar = [&](const PerField& v) {
      if (!divergence) return v[0].dot(direction) / R;
      Scalar sum = v[0].x();  // component c's part along axis c, summed in order
      for (std::size_t c = 1; c < components; ++c) sum += v[c][static_cast<Eigen::Index>(c)];
      return sum / R;
    };
    ProbeResult out;
    const Vec3& x = unit.probes[p];
    if (const auto* n = std::get_if<NormalProbes>(&s.probes)) {
      out.d_over_R = n->d_over_R[p];
      out.position = Vec3(n->d_over_R[p] * R, 0.0, 0.0);
    } else {
      out.d_over_R = std::abs(geometry.signed_distance(x));
      out.position = std::get<PointProbes>(s.probes).points[p];
    }
    out.gamma = g;
    out.exact_gradient = scalar(ref.exact_gradient);
    if (use.fluid) {
      out.fluid.exact = scalar(*ref.fluid) / g;
      out.fluid.exact_error_estimate = ref.fluid_error / R / g;
    }
    if (use.boundary) {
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
      ws.samples.clear();
      for (const PerField& v : fl->values) ws.samples.push_back(error_of(scalar(v) / g));
      return detail::statistics(ws.samples);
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
    if (want.E_smooth && use.smoothed)
      out.E_smooth =
          ErrorValue{ref.affine ? 0.0 : out.exact_gradient - scalar(*ref.smoothed) / g, {}};
    if (!divergence) out.vectors = vectors(unit, ref, use, fl, bd);
    return out;
  }

  static GradientVectors vectors(const UnitScene& unit, const Reference& ref,
                                 const ReferenceParts& use, const Discrete* fl,
                                 const Discrete* bd) {
    const Scalar R = unit.R, g = ref.wall.gamma;
    GradientVectors v;
    v.exact_gradient = ref.exact_gradient[0] / R;
    if (use.fluid) v.fluid.exact = (*ref.fluid)[0] / R / g;
    if (use.boundary) v.boundary.exact = (*ref.boundary)[0] / R / g;
    if (fl) {
      CompensatedSum<Vec3> mean;
      for (const PerField& f : fl->values) mean.add(f[0] / R / g);
      v.fluid.discrete = mean.value() / static_cast<Scalar>(fl->values.size());
    }
    if (bd) v.boundary.discrete = bd->values[0][0] / R / g;
    return v;
  }
};

Evaluator::Claim::Plan::~Plan() {
  if (impl) impl->end(*this);
}

Evaluator::Claim::Claim(std::unique_ptr<Plan> plan) : plan_(std::move(plan)) {}
Evaluator::Claim::Claim(Claim&&) noexcept = default;
Evaluator::Claim& Evaluator::Claim::operator=(Claim&&) noexcept = default;
Evaluator::Claim::~Claim() = default;

Evaluator::Evaluator(EvaluatorOptions options) : impl_(std::make_unique<Impl>()) {
  if (options.threads < 1) throw std::invalid_argument("EvaluatorOptions::threads must be >= 1");
  impl_->options = options;
  if (options.threads > 1) impl_->team = std::make_unique<detail::TaskTeam>(options.threads);
}
Evaluator::~Evaluator() = default;
Evaluator::Evaluator(Evaluator&&) noexcept = default;
Evaluator& Evaluator::operator=(Evaluator&&) noexcept = default;

Evaluator::Claim Evaluator::claim(const Scene& scene) {
  auto plan = std::make_unique<Claim::Plan>();
  plan->scene = &scene;
  impl_->claim(scene, *plan);
  plan->impl = impl_.get();
  return Claim(std::move(plan));
}

SceneResult Evaluator::finish(Claim claim) {
  return impl_->finish(*claim.plan_);
}

SceneResult Evaluator::evaluate(const Scene& scene) {
  return finish(claim(scene));
}

std::vector<SceneResult> Evaluator::evaluate_all(std::span<const Scene> scenes, int threads) {
  if (threads < 1) throw std::invalid_argument("Evaluator::evaluate_all: threads must be >= 1");
  std::vector<SceneResult> results(scenes.size());
  std::mutex order;
  std::size_t next = 0;
  std::size_t failed_at = scenes.size();  // no scene at or after the first failure is claimed
  std::exception_ptr error;
  auto work = [&] {
    std::unique_lock lock(order);
    while (next < failed_at) {
      const std::size_t i = next++;
      try {
        Claim claimed = claim(scenes[i]);
        lock.unlock();
        results[i] = finish(std::move(claimed));
        lock.lock();
      } catch (...) {
        if (!lock.owns_lock()) lock.lock();
        if (i < failed_at) failed_at = i, error = std::current_exception();
      }
    }
  };
  const std::size_t helpers =
      std::min(static_cast<std::size_t>(threads), std::max<std::size_t>(scenes.size(), 1)) - 1;
  std::vector<std::thread> workers;
  workers.reserve(helpers);
  for (std::size_t t = 0; t < helpers; ++t) workers.emplace_back(work);
  work();
  for (std::thread& w : workers) w.join();
  if (error) std::rethrow_exception(error);
  return results;
}

WorkCounters Evaluator::counters() const {
  const std::lock_guard lock(impl_->mutex);
  return impl_->counters;
}

void Evaluator::clear_cache() {
  const std::lock_guard lock(impl_->mutex);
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
