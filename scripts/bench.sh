#!/usr/bin/env bash
# The benchmark: whole runs of shearjam (N x alpha x threads x rate, from pre-sheared states,
# medians of 3) and LAMMPS on the same disk system, in one invocation. Prints the markdown
# table the README shows and writes it, with the JSON of every measurement, to OUT_DIR.
#   scripts/bench.sh [BUILD_DIR] [OUT_DIR]      (make bench; 6-13 minutes)
# Run it on a quiet machine: other processes on the cores change every number. Beside each
# two-thread row: two independent one-thread runs side by side (what the machine gives
# perfectly parallel work); after the table, one thread pinned to each CPU in turn (how unequal
# the cores are: a two-thread run waits for the slower). LAMMPS: the Debian package lammps
# (apt-get install lammps).
set -euo pipefail
src="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$(cd "${1:-$src/build}" && pwd)"
out="${2:-$build/bench-results}"
mkdir -p "$out"
cd "$out"
{
  echo "shearjam $("$build/shearjam" --version | awk '{print $2}'), $(date -u +%Y-%m-%d), $(nproc) cores: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
  echo "(load average before: $(cut -d' ' -f1-3 /proc/loadavg))"
  echo
  "$build/bench/shearjam_bench_runs" --json "$out/bench-runs.json"
  echo
  # Target 3 with the VM's drift taken out: the sizes in one process, in turn (ABBA), from the
  # states the table just used (bench-cache), ratios to N = 256 round by round. Pinned to CPU 0
  # (where taskset exists), as every one-thread comparison in docs/performance.md: unpinned, the
  # process may move between two vCPUs that at times run at different speeds.
  pin=""
  command -v taskset > /dev/null && pin="taskset -c 0"
  echo "Per-particle cost against N = 256, in one process (shearjam_bench_scale: the four sizes in turn, ABBA, one thread${pin:+ pinned to CPU 0}; the median over 10 rounds of each size's ns per particle-step over N = 256's in the same round):"
  echo
  rods256="$src/studies/alpha4/runs/phi=0.9050/rate=0.0001/seed=1/final.gsd"
  [ -f "$rods256" ] || rods256=bench-cache/rods-phi0.905-N256.gsd
  for spec in "0 0.84 bench-cache/disks-phi0.84-N256.gsd disks-phi0.84" "4 0.905 $rods256 rods-phi0.905"; do
    set -- $spec
    echo '```'
    $pin "$build/bench/shearjam_bench_scale" "$1" "$2" 10 0.3 262144 "$3:256" \
      "bench-cache/$4-N1024-x2-v3-blocks.gsd:4096" "bench-cache/$4-N1024-x8-v3-blocks.gsd:65536" \
      "bench-cache/$4-N1024-x16-v3-blocks.gsd:262144"
    echo '```'
  done
  echo
  if command -v lmp > /dev/null; then
    echo "LAMMPS ($(lmp -h | sed -n 's/^Large-scale[^-]*- //p' | head -1)), bench/lammps-disks.in: disks, phi 0.84, rate 1e-4, one thread, median of 3 timed runs of S steps after S steps of pre-shear from a random start (S = 20000 at N = 1024, 1250 at 16384):"
    echo
    echo "| system | N | Heun or Verlet steps/s | ns per particle-step | force evaluations per step |"
    echo "|---|---|---|---|---|"
    for N in 1024 16384; do
      steps=$((20000 * 1024 / N)); [ $steps -lt 1000 ] && steps=1000
      rates=()
      for r in 1 2 3; do
        t=$(lmp -in "$src/bench/lammps-disks.in" -var N $N -var steps $steps -log none | awk '/^Loop time/ {t=$4} END {print t}')
        rates+=("$(awk -v s=$steps -v t="$t" 'BEGIN {printf "%.0f", s / t}')")
      done
      med=$(printf '%s\n' "${rates[@]}" | sort -n | sed -n 2p)
      echo "| LAMMPS disks (gran/hooke, fix viscous, nve/sphere) | $N | $med | $(awk -v r=$med -v n=$N 'BEGIN {printf "%.1f", 1e9 / (r * n)}') | 1 |"
    done
  else
    echo "LAMMPS: not installed (Debian package lammps), comparison skipped."
  fi
} | tee "$out/bench.md"
