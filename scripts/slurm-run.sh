#!/usr/bin/env bash
# Example SLURM batch script for one long state point: runs until the time limit, checkpoints
# on the scheduler's SIGTERM, and resubmits itself until the run is finished.
#
#   sbatch --export=ALL,CONFIG=point.toml,OUT=runs/point scripts/slurm-run.sh
#
# --signal=B:TERM@120 asks SLURM to send SIGTERM to this script 120 s before the limit; the
# script forwards it to shearjam, which finishes the current step, writes a checkpoint and
# exits with status 4. Status 0 means finished (or nothing left to do): no resubmission.
# Any other status (2 bad input, 3 blow-up, 1 I/O) stops the chain for a human to look at.
#SBATCH --job-name=shearjam
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --time=24:00:00
#SBATCH --signal=B:TERM@120
#SBATCH --output=%x-%j.log
set -u
: "${CONFIG:?set CONFIG=path/to/config.toml}" "${OUT:?set OUT=output directory}"
SHEARJAM=${SHEARJAM:-shearjam}

"$SHEARJAM" run "$CONFIG" --out "$OUT" --resume &
pid=$!
trap 'kill -TERM $pid 2>/dev/null' TERM
wait $pid
rc=$?
if [ $rc -gt 128 ]; then wait $pid; rc=$?; fi # wait returned because the trap fired
case $rc in
  0) echo "shearjam: $OUT finished" ;;
  4) echo "shearjam: $OUT checkpointed at the time limit; resubmitting"
     sbatch --export=ALL,CONFIG="$CONFIG",OUT="$OUT" "$0" ;;
  *) echo "shearjam: $OUT stopped with exit status $rc; not resubmitting" >&2 ;;
esac
exit $rc
