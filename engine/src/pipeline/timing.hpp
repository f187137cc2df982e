#pragma once
// The timing of the discrete sums (TimingOptions): a sum is run once for its result and again
// for its time alone; the minimum over the repetitions is reported. Timing never changes a value.

#include <algorithm>
#include <chrono>
#include <limits>

#include "sphbim/evaluator.hpp"

namespace sphbim::detail {

using Clock = std::chrono::steady_clock;

struct Timed {
  Scalar seconds = 0;  ///< minimum over the repetitions
  int repetitions = 0;
};

template <class Work>
Timed time_repeated(const TimingOptions& options, Work&& work) {
  Timed t{std::numeric_limits<Scalar>::infinity(), 0};
  Scalar total = 0;
  do {
    const auto start = Clock::now();
    work();
    const Scalar s = std::chrono::duration<Scalar>(Clock::now() - start).count();
    t.seconds = std::min(t.seconds, s);
    total += s;
    ++t.repetitions;
  } while ((t.repetitions < options.min_repetitions || total < options.min_seconds) &&
           t.repetitions < options.max_repetitions && total < options.enough_seconds);
  return t;
}

}  // namespace sphbim::detail
