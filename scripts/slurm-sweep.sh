#!/usr/bin/env bash
# Example SLURM batch script for a sweep across nodes with MPI: every rank runs state points,
# rank 0 hands them out longest first. 120 s before the time limit SLURM sends SIGTERM to every
# task (--signal=TERM@120, no "B:" so the ranks get it directly); each rank checkpoints its
# running point and the sweep exits with status 4; the script then resubmits itself, and the
# new job skips finished points and resumes the interrupted ones. Exit 0: every point is done.
#
#   sbatch --export=ALL,PLAN=plan.toml,OUT=study scripts/slurm-sweep.sh
#
# srun starts the ranks through SLURM's PMIx (Debian's OpenMPI supports it); on a cluster
# without it use: mpirun -np "$SLURM_NTASKS" shearjam sweep ...
#SBATCH --job-name=shearjam-sweep
#SBATCH --nodes=2
#SBATCH --ntasks-per-node=32
#SBATCH --cpus-per-task=1
#SBATCH --time=24:00:00
#SBATCH --signal=TERM@120
#SBATCH --output=%x-%j.log
set -u
: "${PLAN:?set PLAN=path/to/plan.toml}" "${OUT:?set OUT=sweep directory}"
SHEARJAM=${SHEARJAM:-shearjam}

srun "$SHEARJAM" sweep "$PLAN" --out "$OUT"
rc=$?
case $rc in
  0) echo "shearjam: every point of $PLAN is done in $OUT" ;;
  4) echo "shearjam: time limit reached, points checkpointed; resubmitting"
     sbatch --export=ALL,PLAN="$PLAN",OUT="$OUT" "$0" ;;
  *) echo "shearjam: sweep stopped with exit status $rc (see $OUT/*/run.log); not resubmitting" >&2 ;;
esac
exit $rc
