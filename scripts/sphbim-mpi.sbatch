#!/bin/bash
# One sphbim sweep across the nodes of a Slurm allocation: rank 0 reads the spec and writes the
# output, every other rank computes points.
#
#   sbatch scripts/sphbim-mpi.sbatch SPEC.json OUT.db
#   sbatch --nodes=8 --ntasks-per-node=32 --time=12:00:00 scripts/sphbim-mpi.sbatch SPEC.json OUT.db
#
# Write to a .db file: a job that hits its time limit (or loses a node) leaves every committed
# point in it, and the same command resumes it, computing only the points missing. CSV and JSON
# are written at the end only. OUT must be on a file system rank 0 can lock (flock(2)): a local
# or a shared one that supports it. SPHBIM_MPI points at the binary; by default the release
# build under the folder sbatch was run from (Slurm runs a copy of this script, elsewhere).
# Exit status: 0 done, 2 bad input (nothing computed), 4 some points failed (recorded with their
# reasons, the rest written), anything else an abort (rerun to resume a .db).
#SBATCH --job-name=sphbim-sweep
#SBATCH --nodes=2
#SBATCH --ntasks-per-node=16
#SBATCH --cpus-per-task=1
#SBATCH --time=01:00:00
#SBATCH --output=sphbim-sweep-%j.log

set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: sbatch $0 SPEC.json OUT.(db|csv|json) [sphbim-mpi sweep options]" >&2
  exit 2
fi
spec=$1 out=$2
shift 2
binary=${SPHBIM_MPI:-${SLURM_SUBMIT_DIR:-$PWD}/build/release/server/cli/mpi/sphbim-mpi}
# Each rank evaluates one point at a time: keep the engine's libraries to one thread.
export OMP_NUM_THREADS=1
# srun starts the ranks; Open MPI built with Slurm's PMI support needs nothing more (use
# `mpirun "$binary" ...` instead where srun cannot start MPI jobs).
srun --kill-on-bad-exit=1 "$binary" sweep "$spec" --out "$out" "$@"
