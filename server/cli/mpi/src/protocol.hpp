#pragma once
// What the ranks of `sphbim-mpi` say to each other, and the test hooks.
//
//   1. Rank 0 broadcasts its verdict on the input (kExitOk, or the exit status every rank
//      returns), then, if ok, the spec text; every rank parses it the same way.
//   2. Rank 0 sends each worker batches of point indices (kTagWork: runs of [first, count]),
//      two ahead so that a worker never waits for its next batch; an empty batch stops it.
//   3. A worker answers each batch with one kTagResult message: every point's outcome.
// Rank 0 is the only writer.

#include <mpi.h>

#include <cstdint>
#include <string>
#include <vector>

#include "cli/sweep_writers.hpp"

namespace sphbim::cli::mpi {

inline constexpr int kTagWork = 1;
inline constexpr int kTagResult = 2;

/// The options every rank parses from the same command line.
struct Options {
  std::string spec_path;
  std::string out_path;
  std::int64_t max_points = io::SweepLimits{}.max_points;
  double time_min_seconds = 0;
  Limits limits;
};

/// A batch: runs of consecutive indices, [first, count, first, count, ...].
using Batch = std::vector<std::int64_t>;

/// A batch's points as the output's format renders them (PointRenderer), so that rank 0 only
/// appends their text.
std::string encode(const std::vector<RenderedPoint>& points);
/// Throws std::runtime_error on a malformed message (a bug: the ranks run one program).
std::vector<RenderedPoint> decode(const std::string& bytes);

/// Broadcasts rank 0's `value` (an exit status) to every rank.
int broadcast_int(int value);
/// Broadcasts rank 0's `text` to every rank.
std::string broadcast_text(std::string text);

/// The test hooks, read from the environment of each rank (README: "Test hooks"):
///   SPHBIM_MPI_TEST_ABORT=R:K     rank R calls abort() once it has evaluated K points, its
///                                  last batch unsent: a rank that dies mid-sweep.
///   SPHBIM_MPI_TEST_FAIL=I        the evaluation of point I throws NumericalError.
///   SPHBIM_MPI_TEST_REUSE=1       workers evaluate and render the first point of each batch
///                                  only and send it for every point of the batch: what rank 0
///                                  can hand out and write, with trivial points.
struct TestHooks {
  int abort_rank = -1;
  std::int64_t abort_after = -1;
  std::int64_t fail_index = -1;
  bool reuse = false;
};
TestHooks test_hooks_from_environment();

/// Rank 0: checks the input and broadcasts the verdict, then coordinates and writes; returns
/// the exit status (the same on every rank for a refusal).
int coordinate(const Options& options, int ranks);
/// Every other rank: evaluates what rank 0 sends until told to stop.
int work(const Options& options, int rank);

}  // namespace sphbim::cli::mpi
