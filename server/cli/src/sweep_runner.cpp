#include "cli/sweep_runner.hpp"

#include <chrono>
#include <condition_variable>
#include <exception>
#include <limits>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace sphbim::cli {
namespace {

using Clock = std::chrono::steady_clock;

/// The points a sweep runs, in order: all of the spec's, or the listed ones (a resumed `.db`
/// sweep runs the points its file is missing). n is a point's place in this order.
class PointOrder {
 public:
  PointOrder(const io::SweepSpec& spec, const std::vector<std::int64_t>* listed)
      : listed_(listed),
        size_(listed ? static_cast<std::int64_t>(listed->size()) : io::point_count(spec)) {}
  std::int64_t size() const { return size_; }
  std::int64_t operator[](std::int64_t n) const {
    return listed_ ? (*listed_)[static_cast<std::size_t>(n)] : n;
  }

 private:
  const std::vector<std::int64_t>* listed_;
  std::int64_t size_;
};

/// A point evaluated, waiting for its turn to go to the sink.
struct Evaluated {
  io::SweepPoint point;
  Scene scene;
  SceneResult result;
};

/// The shared state of a parallel sweep, every member guarded by `mutex`.
class ParallelSweep {
 public:
  ParallelSweep(const io::SweepSpec& spec, const PointOrder& order, Evaluator& evaluator,
                SweepSink& sink, const ProgressCallback& progress, const Limits& limits,
                int threads)
      : spec_(spec),
        order_(order),
        evaluator_(evaluator),
        sink_(sink),
        progress_(progress),
        limits_(limits),
        total_(order.size()),
        window_(kReorderPointsPerThread * threads),
        buffer_(static_cast<std::size_t>(window_)) {}

  /// Runs `threads` workers to the end; rethrows the first failing point's exception.
  void run(int threads) {
    std::vector<std::thread> workers;
    for (int t = 0; t < threads; ++t) workers.emplace_back([this] { work(); });
    for (std::thread& w : workers) w.join();
    if (error_) std::rethrow_exception(error_);
  }

  std::int64_t written() const { return written_; }
  double seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  void work() {
    std::unique_lock lock(mutex_);
    for (;;) {
      // 1. The next point, once the reorder buffer has room for it.
      room_.wait(lock, [&] { return stop_ || next_ >= total_ || next_ < written_ + window_; });
      if (stop_ || next_ >= total_) return;
      const std::int64_t index = next_++;  // the point's place in the order
      auto item = std::make_unique<Evaluated>();
      bool turn_taken = false, turn_ended = false;
      try {
        // 2. Its scene parsed without the lock, then claimed in its turn: the claims go in
        //    point order.
        lock.unlock();
        item->point = io::point_at(spec_, order_[index]);
        item->scene = io::scene_of_point(item->point, limits_);
        lock.lock();
        take_turn(lock, index);
        turn_taken = true;
        Evaluator::Claim claim = evaluator_.claim(item->scene);
        end_turn();
        turn_ended = true;
        // 3. Computed without the lock.
        lock.unlock();
        item->result = evaluator_.finish(std::move(claim));
        lock.lock();
        // 4. Into the buffer; every point now next in line goes to the sink.
        buffer_[slot(index)] = std::move(item);
        drain();
      } catch (...) {
        if (!lock.owns_lock()) lock.lock();
        fail(index, std::current_exception());
        if (!turn_ended) {  // the later points' claims wait for this turn
          if (!turn_taken) take_turn(lock, index);
          end_turn();
        }
      }
      room_.notify_all();
    }
  }

  /// Waits until every earlier point has been claimed (or has failed before its claim).
  void take_turn(std::unique_lock<std::mutex>& lock, std::int64_t index) {
    turn_.wait(lock, [&] { return claimed_ == index; });
  }
  void end_turn() {
    ++claimed_;
    turn_.notify_all();
  }

  std::size_t slot(std::int64_t index) const { return static_cast<std::size_t>(index % window_); }

  void drain() {
    while (!stop_ && written_ < total_ && buffer_[slot(written_)]) {
      std::unique_ptr<Evaluated> done = std::move(buffer_[slot(written_)]);
      sink_.add(done->point, done->scene, done->result);
      ++written_;
      if (progress_) progress_({written_, total_, seconds()});
    }
  }

  /// The earliest failing point's exception wins: a sequential sweep would have stopped there.
  void fail(std::int64_t index, std::exception_ptr error) {
    if (index < error_index_) {
      error_index_ = index;
      error_ = std::move(error);
    }
    stop_ = true;
  }

  const io::SweepSpec& spec_;
  const PointOrder& order_;
  Evaluator& evaluator_;
  SweepSink& sink_;
  const ProgressCallback& progress_;
  const Limits& limits_;
  const std::int64_t total_, window_;
  const Clock::time_point start_ = Clock::now();
  std::mutex mutex_;
  std::condition_variable room_, turn_;
  std::vector<std::unique_ptr<Evaluated>> buffer_;  ///< point i at i % window_
  std::int64_t next_ = 0, written_ = 0;
  std::int64_t claimed_ = 0;  ///< points claimed so far: points [0, claimed_)
  bool stop_ = false;
  std::int64_t error_index_ = std::numeric_limits<std::int64_t>::max();
  std::exception_ptr error_;
};

}  // namespace

void check_sweep_points(const io::SweepSpec& spec, const Limits& limits) {
  const std::int64_t count = io::point_count(spec);
  for (std::int64_t i = 0; i < count; ++i) io::scene_of_point(io::point_at(spec, i), limits);
}

SweepSummary run_sweep(const io::SweepSpec& spec, Evaluator& evaluator, SweepSink& sink,
                       const SweepRun& run) {
  const PointOrder order(spec, run.points);
  SweepSummary summary;
  if (run.threads > 1) {
    ParallelSweep sweep(spec, order, evaluator, sink, run.progress, run.limits, run.threads);
    sweep.run(run.threads);
    summary.points = sweep.written();
    summary.seconds = sweep.seconds();
    summary.counters = evaluator.counters();
    return summary;
  }
  const auto start = Clock::now();
  const auto seconds = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  const std::int64_t total = order.size();
  for (std::int64_t n = 0; n < total; ++n) {
    const io::SweepPoint point = io::point_at(spec, order[n]);
    const Scene scene = io::scene_of_point(point, run.limits);
    sink.add(point, scene, evaluator.evaluate(scene));
    summary.points = n + 1;
    if (run.progress) run.progress({n + 1, total, seconds()});
  }
  summary.seconds = seconds();
  summary.counters = evaluator.counters();
  return summary;
}

}  // namespace sphbim::cli
