#!/usr/bin/env bash
# `shearjam sweep`: bad plans rejected before anything runs; --dry-run; a local sweep and an
# MPI sweep (mpirun -np 2) both bit-identical to running each point alone; a sweep stopped
# by SIGTERM, and an MPI sweep with one worker killed by kill -9 and the ranks SIGTERMed,
# finish on restart with every point complete, none run twice to completion, results
# identical; [init] from = "previous" chains the rates.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh" "$1"
same() { $py "$here/compare_runs.py" "$1" "$2" || fail "$2 is not identical to $1"; }
mpi=(mpirun --oversubscribe -np 2)
[ "$(id -u)" -eq 0 ] && mpi=(mpirun --allow-run-as-root --oversubscribe -np 2)

cat > plan.toml <<'TOML'
[system]
N = 64
alpha = 1.0
[shear]
rate = 1e-3
strain = 2.0
discard = 0.2
[output]
sample_every = 0.01
trajectory_every = 0.25
checkpoint_every = 0.1
[sweep]
"system.phi" = { start = 0.80, stop = 0.82, step = 0.01 }
"shear.rate" = [2e-3, 1e-3]
"system.seed" = [1]
TOML
names="phi=0.8000/rate=0.002/seed=1 phi=0.8000/rate=0.001/seed=1 phi=0.8100/rate=0.002/seed=1
phi=0.8100/rate=0.001/seed=1 phi=0.8200/rate=0.002/seed=1 phi=0.8200/rate=0.001/seed=1"

# bad plans: rejected with the key and value named, nothing created
bad() { # plan-suffix expected-message
  sed '/^\[sweep\]/,$d' plan.toml > bad.toml
  printf '[sweep]\n%b\n' "$1" >> bad.toml
  set +e; "$SHEARJAM" sweep bad.toml --out badout 2> err.txt; local rc=$?; set -e
  [ $rc -eq 2 ] || fail "bad plan '$1': exit $rc"
  grep -qF -- "$2" err.txt || fail "bad plan '$1': $(cat err.txt)"
  [ ! -e badout ] || fail "bad plan created the output directory"
}
bad '"system.phii" = [0.8]' 'unknown key system.phii'
bad '"system.phi" = []' 'axis "system.phi" is empty'
bad '"system.phi" = [0.8, 1.2]' 'sweep point phi=1.2000: config: system.phi = 1.2 is out of range'
bad '"shear.rate" = { start = 1e-3, stop = 1e-2 }' 'range needs numbers start, stop, step'
bad 'phi = [0.8]' 'must name section.key'

# --dry-run: every point with its status and cost, nothing run
"$SHEARJAM" sweep plan.toml --out dry --dry-run > dry.txt
[ "$(grep -c '^new ' dry.txt)" -eq 6 ] || fail "dry run: $(cat dry.txt)"
[ ! -e dry ] || fail "dry run created the output directory"

# reference: each point alone
for n in $names; do
  phi=$(echo "$n" | sed 's/phi=\([0-9.]*\).*/\1/'); rate=$(echo "$n" | sed 's/.*rate=\([0-9.e-]*\).*/\1/')
  sed '/^\[sweep\]/,$d' plan.toml > alone.toml
  "$SHEARJAM" run alone.toml --quiet --out "alone/$n" --set system.phi="$phi" --set shear.rate="$rate" > /dev/null \
    || fail "run $n"
done
t0=$(date +%s.%N)
"$SHEARJAM" sweep plan.toml --out local --jobs 2 --quiet || fail "local sweep"
T=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { print b - a }') # wall time of a whole sweep
at() { awk -v a="$T" -v b="$1" 'BEGIN { printf "%.3f", a * b }'; }
for n in $names; do same "alone/$n" "local/$n"; done
echo "ok: local sweep identical to single runs"
"${mpi[@]}" "$SHEARJAM" sweep plan.toml --out mpi --quiet > mpi.log 2>&1 || fail "mpi sweep: $(cat mpi.log)"
for n in $names; do same "alone/$n" "mpi/$n"; done
echo "ok: mpirun -np 2 sweep identical to single runs"

# a second invocation on a finished sweep runs nothing
before=$(find local -name summary.json -printf '%p %T@\n' | sort)
"$SHEARJAM" sweep plan.toml --out local --jobs 2 --quiet || fail "rerun"
[ "$(find local -name summary.json -printf '%p %T@\n' | sort)" = "$before" ] || fail "finished points were rerun"

# local: SIGTERM mid-sweep, then the same command again
# (T is one measurement of a short sweep: when the sweep is done before the signal, again earlier)
frac=0.5
for tries in 1 2 3 4 5; do
  rm -rf stop
  "$SHEARJAM" sweep plan.toml --out stop --jobs 2 --quiet & pid=$!
  sleep "$(at "$frac")" # the first round of points done, the second running
  kill -TERM $pid 2> /dev/null || true
  set +e; wait $pid; rc=$?; set -e
  [ $rc -eq 0 ] || break
  frac=$(awk -v a="$frac" 'BEGIN { print a * 0.7 }')
done
[ $rc -eq 4 ] || fail "stopped sweep exit $rc (sweep takes $T s)"
done_before=$(find stop -name summary.json -printf '%p %T@\n' | sort)
[ "$(find stop -name checkpoint.bin | wc -l)" -ge 1 ] || fail "no checkpoints after the stop"
"$SHEARJAM" sweep plan.toml --out stop --jobs 2 --quiet || fail "restarted sweep"
for n in $names; do same "alone/$n" "stop/$n"; done
while read -r line; do
  [ -z "$line" ] && continue
  grep -qxF "$line" <(find stop -name summary.json -printf '%p %T@\n') || fail "finished point rerun: $line"
done <<< "$done_before"
echo "ok: SIGTERM and restart (local)"

# MPI: kill -9 one worker's run, SIGTERM every rank, restart
"${mpi[@]}" "$SHEARJAM" sweep plan.toml --out mstop --quiet > mstop.log 2>&1 & mpid=$!
sleep "$(at 0.3)"
victim=""
for tries in $(seq 100); do # a point is running most of the time; wait for one (<= 5 s)
  victim=$(pgrep -f "shearjam run .*--out mstop/" | head -1 || true)
  [ -n "$victim" ] && break
  sleep 0.05
done
[ -n "$victim" ] || fail "no running point to kill -9 (sweep takes $T s)"
kill -9 "$victim"
sleep "$(at 0.1)"
pkill -TERM -f "shearjam sweep plan.toml --out mstop" || true
set +e; wait $mpid; set -e
"${mpi[@]}" "$SHEARJAM" sweep plan.toml --out mstop --quiet >> mstop.log 2>&1 || fail "mpi restart: $(cat mstop.log)"
for n in $names; do same "alone/$n" "mstop/$n"; done
$py -c "import json; s = json.load(open('mstop/sweep-state.json')); assert all(p['status'] == 'done' for p in s['points']), s" \
  || fail "state file"
echo "ok: kill -9 of a worker + SIGTERM of the ranks, restart (MPI)"

# [init] from = "previous": the lower rate starts from the final configuration of the higher
sed 's/^"system.phi".*/"system.phi" = [0.81]/' plan.toml > chain.toml
printf '[init]\nfrom = "previous"\n' >> chain.toml
"$SHEARJAM" sweep chain.toml --out chain --dry-run | grep -q 'starts from phi=0.8100/rate=0.002' || fail "chain dry run"
"$SHEARJAM" sweep chain.toml --out chain --jobs 2 --quiet || fail "chain sweep"
$py - <<'PY' || fail "chain start"
import gsd.hoomd, numpy as np
a = gsd.hoomd.open("chain/phi=0.8100/rate=0.002/seed=1/final.gsd", "rb")[0].log
b = gsd.hoomd.open("chain/phi=0.8100/rate=0.001/seed=1/trajectory.gsd", "rb")[0].log
for k in ["particles/shearjam/x", "particles/shearjam/theta"]:
    assert (np.asarray(a[k]) == np.asarray(b[k])).all(), k
PY
echo "sweep: all checks passed"
