// sphbim-mpi sweep SPEC.json --out FILE.csv|FILE.json|FILE.db: one sweep across the ranks of
// an MPI job. Rank 0 reads the spec, writes the file and hands the points out; every other rank
// evaluates them (protocol.hpp). Needs at least 2 ranks; `sphbim sweep` is the one-process run.

#include <mpi.h>

#include <cstdio>

#include "cli/cli_support.hpp"
#include "protocol.hpp"
#include "report/timing.hpp"

namespace {

using namespace sphbim::cli;

/// The command line, parsed the same way on every rank; only rank 0 speaks.
int parse(int argc, char** argv, int rank, mpi::Options& options, bool& run) {
  CLI::App app{"sphbim-mpi: one sphbim sweep across the ranks of an MPI job (mpirun, srun)"};
  app.require_subcommand(1);
  CLI::App* sweep = app.add_subcommand(
      "sweep",
      "Run a parameter sweep on every rank and write CSV, JSON or the service's SQLite "
      "file from rank 0; an interrupted .db sweep resumes");
  sweep->add_option("spec", options.spec_path, "Sweep spec JSON file, or - for standard input")
      ->required();
  sweep
      ->add_option(
          "--out,-o", options.out_path,
          "Output file; its extension picks the format (" + supported_sweep_extensions() + ")")
      ->required();
  sweep->add_option("--max-points", options.max_points, "Refuse sweeps with more points")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  options.time_min_seconds = sphbim::report::kDefaultTimingSeconds;
  sweep
      ->add_option("--time-min-seconds", options.time_min_seconds,
                   sphbim::report::kTimingOptionHelp)
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  add_limit_options(*sweep, options.limits);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int status = rank == 0 ? app.exit(e) : e.get_exit_code();
    return status == 0 ? kExitOk : kExitBadInput;
  }
  run = true;
  return kExitOk;
}

int run_rank(int argc, char** argv) {
  int rank = 0, ranks = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  // 1. Every rank parses the same command line, so all agree on a usage error unasked.
  mpi::Options options;
  bool run = false;
  if (const int status = parse(argc, argv, rank, options, run); !run) return status;
  // 2. One rank has no worker: refused (every rank sees the size, so none waits).
  if (ranks < 2) {
    std::fprintf(stderr,
                 "sphbim-mpi: error: ranks: 1 rank: sphbim-mpi needs at least 2 (rank 0 writes, "
                 "the others compute); run `sphbim sweep` for one process\n");
    return kExitBadInput;
  }
  // 3. Rank 0 coordinates, the others work; both broadcast the verdict on the input first.
  return rank == 0 ? mpi::coordinate(options, ranks) : mpi::work(options, rank);
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  const int status = run_rank(argc, argv);
  MPI_Finalize();
  return status;
}
