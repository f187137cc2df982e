// Rank 0 of sphbim-mpi: checks the input and tells every rank the verdict, hands the points out
// in batches sized by their estimated cost, and writes every outcome, in point order for CSV
// and JSON.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <list>
#include <map>
#include <memory>
#include <thread>

#include "cli/cli_support.hpp"
#include "cli/sweep_writers.hpp"
#include "io/sweep_spec.hpp"
#include "protocol.hpp"

namespace sphbim::cli::mpi {
namespace {

using Clock = std::chrono::steady_clock;

/// The larger the batch the fewer messages, the smaller the better the balance at the end.
constexpr std::size_t kMaxBatchPoints = 1024;
/// Batches a worker holds: the one it computes and the next, so it never waits for rank 0.
constexpr int kBatchesAhead = 2;
/// How often the .db file commits what arrived: what a killed job loses at most.
constexpr double kFlushSeconds = 0.05;
/// Failed points named on stderr; the rest are counted.
constexpr int kFailuresShown = 10;

/// A point's work, roughly: the fluid sum's particles times the realizations, plus the faces.
/// Only ratios matter, to size batches.
double estimated_cost(const Scene& scene) {
  const int d = scene.dimension;
  const double realizations =
      scene.particles.disorder.sigma > 0 ? scene.particles.disorder.realizations : 1;
  const double particles = std::pow(scene.particles.R_over_dx, d) * realizations;
  const double faces = std::pow(scene.faces.R_over_dl * scene.faces.points_per_face, d - 1);
  return particles + faces + 1;
}

/// What rank 0 knows once the input is accepted.
struct Sweep {
  io::Json spec_json;
  io::SweepSpec spec;
  std::int64_t total = 0;
  std::unique_ptr<SweepWriter> writer;
  std::vector<std::int64_t> todo;  ///< the indices to compute, ascending
  std::vector<double> cost;        ///< of todo[i]
};

/// 1. The input, checked as `sphbim sweep` checks it; throws io::InputError naming the key or
/// the option.
Sweep prepare(const Options& options, int ranks) {
  Sweep s;
  s.spec_json = io::parse_json_text(read_input(options.spec_path));
  s.spec = io::sweep_from_json(s.spec_json, {options.max_points});
  s.total = io::point_count(s.spec);
  if (s.total < ranks - 1) {
    throw io::InputError("ranks", std::to_string(ranks) + " ranks for a sweep of " +
                                      std::to_string(s.total) + " points: at most " +
                                      std::to_string(s.total + 1) +
                                      " (rank 0 writes, every other rank needs a point)");
  }
  std::vector<double> cost(static_cast<std::size_t>(s.total));
  for (std::int64_t i = 0; i < s.total; ++i) {
    // scene_of_point refuses a bad point as `sphbim sweep` does, before any work.
    cost[static_cast<std::size_t>(i)] =
        estimated_cost(io::scene_of_point(io::point_at(s.spec, i), options.limits));
  }
  s.writer = make_sweep_writer(options.out_path, {s.spec_json, s.spec});
  if (auto remaining = s.writer->remaining()) {
    s.todo = std::move(*remaining);
  } else {
    s.todo.resize(cost.size());
    for (std::int64_t i = 0; i < s.total; ++i) s.todo[static_cast<std::size_t>(i)] = i;
  }
  for (const std::int64_t i : s.todo) s.cost.push_back(cost[static_cast<std::size_t>(i)]);
  return s;
}

/// 2. The points in batches: guided self-scheduling by cost (a quarter of each worker's share
/// of what is left), so that costly and cheap points mix and the last batches are small;
/// consecutive points, which share the terms of their R/dx or R/dl, go together.
class Dispatcher {
 public:
  Dispatcher(const Sweep& sweep, int workers) : sweep_(sweep), workers_(workers) {
    for (const double c : sweep.cost) left_ += c;
  }
  bool empty() const { return next_ == sweep_.todo.size(); }
  Batch next() {
    const double target = left_ / (4.0 * workers_);
    Batch batch;
    double cost = 0;
    std::size_t points = 0;
    while (!empty() && points < kMaxBatchPoints && (points == 0 || cost < target)) {
      const std::int64_t index = sweep_.todo[next_];
      if (!batch.empty() && batch[batch.size() - 2] + batch.back() == index) {
        ++batch.back();
      } else {
        batch.insert(batch.end(), {index, 1});
      }
      cost += sweep_.cost[next_];
      ++next_;
      ++points;
    }
    left_ -= cost;
    return batch;
  }

 private:
  const Sweep& sweep_;
  int workers_;
  std::size_t next_ = 0;
  double left_ = 0;
};

/// Work messages in flight: MPI_Isend, so that rank 0 never waits for a busy worker.
class Outbox {
 public:
  void send(Batch batch, int worker) {
    sent_.push_back({std::move(batch), MPI_REQUEST_NULL});
    Sent& s = sent_.back();
    MPI_Isend(s.batch.data(), static_cast<int>(s.batch.size()), MPI_INT64_T, worker, kTagWork,
              MPI_COMM_WORLD, &s.request);
    for (auto it = sent_.begin(); it != sent_.end();) {
      int done = 0;
      MPI_Test(&it->request, &done, MPI_STATUS_IGNORE);
      it = done ? sent_.erase(it) : std::next(it);
    }
  }
  ~Outbox() {
    for (Sent& s : sent_) MPI_Wait(&s.request, MPI_STATUS_IGNORE);
  }

 private:
  struct Sent {
    Batch batch;
    MPI_Request request;
  };
  std::list<Sent> sent_;
};

struct Tally {
  std::int64_t computed = 0, failed = 0;
};

/// 3. Every point to the writer, as the worker rendered it: the .db file takes them as they
/// come, CSV and JSON in point order (out-of-order ones wait in `waiting_`).
class Collector {
 public:
  Collector(Sweep& sweep, const Options& options)
      : sweep_(sweep), in_order_(std::filesystem::path(options.out_path).extension() != ".db") {}
  void take(std::vector<RenderedPoint> points, Tally& tally) {
    for (RenderedPoint& p : points) {
      ++tally.computed;
      if (p.reason) note_failure(p, tally);
      if (in_order_) {
        waiting_.emplace(p.index, std::move(p));
      } else {
        sweep_.writer->add_rendered(p);
      }
    }
    while (written_ < sweep_.todo.size()) {
      auto it = waiting_.find(sweep_.todo[written_]);
      if (it == waiting_.end()) break;
      sweep_.writer->add_rendered(it->second);
      waiting_.erase(it);
      ++written_;
    }
    if (Clock::now() - flushed_ > std::chrono::duration<double>(kFlushSeconds)) {
      sweep_.writer->flush();
      flushed_ = Clock::now();
    }
  }

 private:
  static void note_failure(const RenderedPoint& p, Tally& tally) {
    if (++tally.failed <= kFailuresShown) {
      std::fprintf(stderr, "sphbim-mpi: point %lld failed: %s\n", static_cast<long long>(p.index),
                   p.reason->c_str());
    }
  }

  Sweep& sweep_;
  bool in_order_;
  std::map<std::int64_t, RenderedPoint> waiting_;
  std::size_t written_ = 0;
  Clock::time_point flushed_ = Clock::now();
};

/// Waits for the next result without taking a core: Open MPI's MPI_Probe busy-polls, which on
/// a node with a worker per core would slow one worker to half speed. Polls with a sleep that
/// grows to kMaxPollSleep (200 us: a few thousand wake-ups a second, ~1% of a core), so a result
/// waits at most that long.
std::string receive_result(int& worker) {
  constexpr auto kMaxPollSleep = std::chrono::microseconds(200);
  MPI_Status status;
  auto sleep = std::chrono::microseconds(10);
  for (int found = 0;;) {
    MPI_Iprobe(MPI_ANY_SOURCE, kTagResult, MPI_COMM_WORLD, &found, &status);
    if (found) break;
    std::this_thread::sleep_for(sleep);
    sleep = std::min(2 * sleep, kMaxPollSleep);
  }
  int size = 0;
  MPI_Get_count(&status, MPI_CHAR, &size);
  std::string bytes(static_cast<std::size_t>(size), '\0');
  MPI_Recv(bytes.data(), size, MPI_CHAR, status.MPI_SOURCE, kTagResult, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  worker = status.MPI_SOURCE;
  return bytes;
}

/// Steps 2 and 3 until every point is written and every worker told to stop.
Tally run(Sweep& sweep, const Options& options, int ranks) {
  const int workers = ranks - 1;
  Dispatcher dispatcher(sweep, workers);
  Outbox outbox;
  Collector collector(sweep, options);
  std::vector<int> ahead(static_cast<std::size_t>(ranks), 0);
  const auto feed = [&](int worker) {
    auto& held = ahead[static_cast<std::size_t>(worker)];
    while (held < kBatchesAhead && !dispatcher.empty()) {
      outbox.send(dispatcher.next(), worker);
      ++held;
    }
    if (held == 0) outbox.send({}, worker);  // nothing left: stop
  };
  for (int worker = 1; worker < ranks; ++worker) feed(worker);
  Tally tally;
  while (tally.computed < static_cast<std::int64_t>(sweep.todo.size())) {
    int worker = 0;
    const std::string bytes = receive_result(worker);
    --ahead[static_cast<std::size_t>(worker)];
    collector.take(decode(bytes), tally);
    feed(worker);
  }
  return tally;
}

void print_summary(const Sweep& s, const Tally& t, double seconds, int ranks,
                   const std::string& out_path) {
  const auto left = static_cast<std::int64_t>(s.todo.size());
  if (left != s.total) {
    std::fprintf(stderr, "sphbim-mpi: sweep: %s held %lld of %lld points already\n",
                 out_path.c_str(), static_cast<long long>(s.total - left),
                 static_cast<long long>(s.total));
  }
  std::fprintf(stderr,
               "sphbim-mpi: sweep: %lld points computed on %d workers in %.3f s (%.1f points/s), "
               "%lld failed; wrote %s\n",
               static_cast<long long>(t.computed), ranks - 1, seconds,
               seconds > 0 ? static_cast<double>(t.computed) / seconds : 0.0,
               static_cast<long long>(t.failed), out_path.c_str());
}

}  // namespace

int coordinate(const Options& options, int ranks) {
  // 1. The verdict on the input, to every rank: a refusal ends them all.
  Sweep sweep;
  const int verdict = run_guarded([&] {
    sweep = prepare(options, ranks);
    return kExitOk;
  });
  if (broadcast_int(verdict) != kExitOk) return verdict;
  broadcast_text(sweep.spec_json.dump());
  // 2. The points out, the outcomes in. A failure here (the file cannot be written) cannot
  // be told to workers waiting for their next batch: the job ends.
  const auto start = Clock::now();
  Tally tally;
  const int status = run_guarded([&] {
    tally = run(sweep, options, ranks);
    sweep.writer->commit();
    return kExitOk;
  });
  if (status != kExitOk) MPI_Abort(MPI_COMM_WORLD, status);
  print_summary(sweep, tally, std::chrono::duration<double>(Clock::now() - start).count(), ranks,
                options.out_path);
  return tally.failed > 0 ? kExitSomeFailed : kExitOk;
}

}  // namespace sphbim::cli::mpi
