// A worker rank of sphbim-mpi: one Evaluator for all the points it is given, so the terms its
// points share (consecutive points of a batch, often) are computed once; each batch's outcomes
// go back to rank 0 in one message. A point whose evaluation throws is sent back failed, with
// the exception's message as its reason (as the service's workers record it).

#include <cstdlib>

#include "cli/cli_support.hpp"
#include "cli/sweep_writers.hpp"
#include "io/sweep_spec.hpp"
#include "protocol.hpp"
#include "report/timing.hpp"
#include "sphbim/evaluator.hpp"

namespace sphbim::cli::mpi {
namespace {

/// The service keeps reasons this short (a message from deep in the engine can be long).
constexpr std::size_t kMaxReasonLength = 1000;

Batch receive_batch() {
  MPI_Status status;
  MPI_Probe(0, kTagWork, MPI_COMM_WORLD, &status);
  int size = 0;
  MPI_Get_count(&status, MPI_INT64_T, &size);
  Batch batch(static_cast<std::size_t>(size));
  MPI_Recv(batch.data(), size, MPI_INT64_T, 0, kTagWork, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return batch;
}

class Worker {
 public:
  Worker(const Options& options, int rank, const io::SweepSpec& spec)
      : options_(options),
        rank_(rank),
        spec_(spec),
        hooks_(test_hooks_from_environment()),
        render_(make_point_renderer(options.out_path, spec)),
        evaluator_(evaluator_options(options)) {}

  /// One batch's points, rendered.
  std::vector<RenderedPoint> run(const Batch& batch) {
    std::vector<RenderedPoint> points;
    for (std::size_t run = 0; run + 1 < batch.size(); run += 2) {
      for (std::int64_t index = batch[run]; index < batch[run] + batch[run + 1]; ++index) {
        if (hooks_.reuse && !points.empty()) {
          points.push_back(points.front());
          points.back().index = index;
          continue;
        }
        const io::SweepPoint point = io::point_at(spec_, index);
        points.push_back(render_(point, evaluate(point)));
        if (++evaluated_ == hooks_.abort_after && rank_ == hooks_.abort_rank) std::abort();
      }
    }
    return points;
  }

 private:
  static EvaluatorOptions evaluator_options(const Options& options) {
    EvaluatorOptions e;
    e.limits = options.limits;
    e.timing = report::sweep_timing(options.time_min_seconds);
    return e;
  }

  PointOutcome evaluate(const io::SweepPoint& point) {
    const std::int64_t index = point.index;
    const Scene scene = io::scene_of_point(point, options_.limits);  // checked by rank 0
    PointOutcome outcome;
    try {
      if (index == hooks_.fail_index) {
        throw NumericalError("test hook SPHBIM_MPI_TEST_FAIL: point " + std::to_string(index));
      }
      outcome = point_outcome(scene, evaluator_.evaluate(scene));
    } catch (const std::exception& e) {
      outcome.hash = io::point_hash(scene);
      outcome.reason = e.what();
      if (outcome.reason.empty()) outcome.reason = "the computation threw an exception";
      if (outcome.reason.size() > kMaxReasonLength) outcome.reason.resize(kMaxReasonLength);
    }
    return outcome;
  }

  const Options& options_;
  int rank_;
  const io::SweepSpec& spec_;
  TestHooks hooks_;
  PointRenderer render_;
  Evaluator evaluator_;
  std::int64_t evaluated_ = 0;
};

}  // namespace

int work(const Options& options, int rank) {
  // 1. Rank 0's verdict on the input; a refusal ends this rank with its status, silently.
  if (const int verdict = broadcast_int(kExitOk); verdict != kExitOk) return verdict;
  const io::SweepSpec spec =
      io::sweep_from_json(io::parse_json_text(broadcast_text({})), {options.max_points});
  // 2. Batches until the empty one.
  Worker worker(options, rank, spec);
  for (Batch batch = receive_batch(); !batch.empty(); batch = receive_batch()) {
    const std::string bytes = encode(worker.run(batch));
    MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_CHAR, 0, kTagResult, MPI_COMM_WORLD);
  }
  return kExitOk;
}

}  // namespace sphbim::cli::mpi
