#pragma once
// Evaluates scenes, every wall through the same pipeline. An Evaluator keeps the terms it
// computed, keyed by exactly what each depends on: the fluid term on the kernel, field,
// operator, particles and probe; the boundary term on the kernel, field, operator, faces and
// probe; the continuous references on neither discretisation; all of them on the wall, whose
// geometry is kept between scenes. A sweep over R/dx x R/dl therefore computes N_dx + N_dl
// discrete terms, not N_dx * N_dl. Several threads may evaluate scenes with one Evaluator at
// once and still compute each shared term once (claim, then finish; see claim()).

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include "sphbim/result.hpp"
#include "sphbim/scene.hpp"

namespace sphbim {

/// What the evaluator actually computed, for tests and the cost report.
struct WorkCounters {
  std::int64_t fluid_discrete = 0;     ///< discrete fluid terms computed (probe x realization set)
  std::int64_t boundary_discrete = 0;  ///< discrete boundary terms computed
  std::int64_t fluid_exact = 0;        ///< continuous fluid references computed
  std::int64_t boundary_exact = 0;     ///< continuous boundary references computed
  std::int64_t particles_generated = 0;
  std::int64_t faces_generated = 0;
  std::int64_t cache_hits = 0;
};

/// How discrete sums are timed. One evaluation can take nanoseconds: each sum is repeated
/// until it ran at least `min_repetitions` times and for at least `min_seconds` in total (at
/// most `max_repetitions`, and no more once its runs took `enough_seconds`: a sum that long is
/// timed well by one run, and every repetition would add its whole cost to the sweep), and the
/// minimum time of one repetition is reported. Timing never changes a computed value.
struct TimingOptions {
  int min_repetitions = 1;
  Scalar min_seconds = 0.0;
  int max_repetitions = 100000;
  Scalar enough_seconds = std::numeric_limits<Scalar>::infinity();
};

struct EvaluatorOptions {
  bool reuse_terms = true;  ///< keep computed terms for later scenes
  Limits limits;
  TimingOptions timing;
  /// Evaluate a 2D planar wall through the polygon geometry (the plane as one line of faces)
  /// instead of the plane's own: the same numbers by the general route, for verification and
  /// for the benchmark's polygon/plane ratio.
  bool plane_as_polygon = false;
  /// Threads of one evaluation (at least 1): the realizations of a disordered fluid sum, and
  /// the lattice runs of a large ordered sum, are spread over them. Every result is the same,
  /// bit for bit, for every number of threads. Only one evaluation at a time uses them (when
  /// several run at once, the others sum alone).
  int threads = 1;
};

class Evaluator {
 public:
  explicit Evaluator(EvaluatorOptions options = {});
  ~Evaluator();
  Evaluator(Evaluator&&) noexcept;
  Evaluator& operator=(Evaluator&&) noexcept;

  /// A scene's claim on the cache, between claim() and finish().
  class Claim {
   public:
    Claim(Claim&&) noexcept;
    Claim& operator=(Claim&&) noexcept;
    ~Claim();
    struct Plan;

   private:
    friend class Evaluator;
    explicit Claim(std::unique_ptr<Plan> plan);
    std::unique_ptr<Plan> plan_;
  };

  /// Validates the scene and decides, as evaluating the scenes in the order of their claims
  /// one after another would, which terms it finds in the cache and which it computes (those
  /// are then its own: other scenes that need them wait for them). Thread-safe and quick; the
  /// scene must outlive the claim. Throws InvalidScene.
  Claim claim(const Scene& scene);
  /// Computes the claimed terms, waits for the shared ones and assembles the result: the same
  /// result, counters and reuse flags as evaluating the scenes one by one in claim order.
  /// Thread-safe: several claims may be finished at once, each by one thread. A claim dropped
  /// without finish() gives its terms back. Throws NumericalError.
  SceneResult finish(Claim claim);

  /// claim() then finish(). Throws InvalidScene or NumericalError.
  SceneResult evaluate(const Scene& scene);
  /// Every scene, `threads` at once (at least 1): each claims in scene order and is finished
  /// concurrently, so the results, counters and reuse flags are those of evaluate() on each in
  /// turn, the times aside. A failing scene stops the claims after it; once the others have
  /// ended, the first failure in scene order is rethrown.
  std::vector<SceneResult> evaluate_all(std::span<const Scene> scenes, int threads);

  /// The counters of every scene finished so far (a snapshot).
  WorkCounters counters() const;
  void clear_cache();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One-shot evaluation without reuse.
SceneResult evaluate(const Scene& scene, const Limits& limits = {});

/// Version of the numerics, stored with every result so it can be reproduced.
const char* engine_version();

}  // namespace sphbim
