#pragma once
// Evaluates scenes, every wall through the same pipeline. An Evaluator keeps the terms it
// computed, keyed by exactly what each depends on: the fluid term on the kernel, field,
// operator, particles and probe; the boundary term on the kernel, field, operator, faces and
// probe; the continuous references on neither discretisation; all of them on the wall, whose
// geometry is kept between scenes. A sweep over R/dx x R/dl therefore computes N_dx + N_dl
// discrete terms, not N_dx * N_dl. An Evaluator is not thread-safe: give each worker thread its
// own.

#include <cstdint>
#include <functional>
#include <memory>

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
/// most `max_repetitions`), and the minimum time of one repetition is reported. Timing never
/// changes a computed value.
struct TimingOptions {
  int min_repetitions = 1;
  Scalar min_seconds = 0.0;
  int max_repetitions = 100000;
};

struct EvaluatorOptions {
  bool reuse_terms = true;  ///< keep computed terms for later scenes
  Limits limits;
  TimingOptions timing;
  /// Evaluate a 2D planar wall through the polygon geometry (the plane as one line of faces)
  /// instead of the plane's own: the same numbers by the general route, for verification and
  /// for the benchmark's polygon/plane ratio.
  bool plane_as_polygon = false;
};

class Evaluator {
 public:
  explicit Evaluator(EvaluatorOptions options = {});
  ~Evaluator();
  Evaluator(Evaluator&&) noexcept;
  Evaluator& operator=(Evaluator&&) noexcept;

  /// Validates, then evaluates every probe of the scene. Throws InvalidScene or NumericalError.
  SceneResult evaluate(const Scene& scene);

  const WorkCounters& counters() const;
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
