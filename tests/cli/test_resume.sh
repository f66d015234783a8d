#!/usr/bin/env bash
# Runs that survive: interrupted runs (SIGTERM, SIGINT, kill -9 at several moments, kill -9 in
# the middle of a checkpoint write and of a trajectory frame) resumed with --resume give
# results bit for bit identical to an uninterrupted run; extending a finished run by raising
# shear.strain equals running to that strain at once; damaged checkpoints and changed configs
# are refused without touching anything; trajectories read back with python3-gsd.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh" "$1"
same() { $py "$here/compare_runs.py" "$1" "$2" || fail "$2 is not identical to $1"; }

cat > run.toml <<'TOML'
[system]
N = 128
alpha = 2.0
phi = 0.84
[shear]
rate = 1e-3
strain = 2.0
discard = 0.5
[output]
sample_every = 0.01
trajectory_every = 0.25
checkpoint_every = 0.2
TOML
run() { "$SHEARJAM" run run.toml --quiet "$@"; }

t0=$(date +%s.%N)
run --out ref > /dev/null || fail "reference run"
T=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')
mul() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.3f", a * b }'; }
$py "$here/check_gsd.py" ref 128 2.0 1.4 1e-3 0.02 0.25 2.0 || fail "gsd read-back"

# Interrupt after a fraction of the reference wall time, resume until done, compare. The
# machine's speed varies from run to run (T is one measurement, and the run is short): when the
# run finishes before the signal arrives, the same case is repeated with an earlier signal.
interrupt() { # name signal fraction
  local dir=$1 sig=$2 frac=$3 rc tries
  for tries in 1 2 3 4 5; do
    rm -rf "$dir"
    "$SHEARJAM" run run.toml --quiet --out "$dir" > /dev/null 2> "$dir.err" & # not via run(): $! must be shearjam
    local pid=$!
    sleep "$(mul "$T" "$frac")"
    kill -s "$sig" $pid 2> /dev/null || true
    set +e; wait $pid; rc=$?; set -e
    [ $rc -eq 0 ] || break
    echo "note: $dir finished before SIG$sig at $(mul "$T" "$frac") s; again, earlier"
    frac=$(mul "$frac" 0.7)
  done
  case $sig in
    TERM|INT) [ $rc -eq 4 ] || fail "$dir: exit $rc after SIG$sig (expected 4)"
              grep -q 'continue with --resume' "$dir.err" || fail "$dir: no message" ;;
    KILL) [ $rc -eq 137 ] || fail "$dir: exit $rc after kill -9" ;;
  esac
  ls "$dir" | grep -q '\.tmp\.' && echo "note: $dir holds a temporary file of the killed write"
  run --out "$dir" --resume > /dev/null || fail "$dir: resume"
  same ref "$dir"
  echo "ok: $dir (SIG$sig at $(mul "$T" "$frac") s)"
}
interrupt term1 TERM 0.3
interrupt int1 INT 0.6
interrupt kill0 KILL 0.02
interrupt kill1 KILL 0.35
interrupt kill2 KILL 0.7
interrupt kill3 KILL 0.9

# kill -9 in the middle of the 4th checkpoint write and between a frame's data and its index
for fault in checkpoint:4 trajectory:3; do
  d="fault-${fault%%:*}"
  set +e; SHEARJAM_FAULT=$fault run --out "$d" > /dev/null 2>&1; rc=$?; set -e
  [ $rc -eq 137 ] || fail "$d: exit $rc (fault not hit?)"
  run --out "$d" --resume > /dev/null || fail "$d: resume"
  same ref "$d"
  echo "ok: $d"
done

# --resume where nothing exists yet starts from the beginning
run --out fresh --resume > /dev/null || fail "fresh --resume"
same ref fresh

# extending a finished run to a larger strain equals running there at once
run --out ext --set shear.strain=1.0 > /dev/null || fail "short run"
run --out ext --resume > /dev/null || fail "extension"
same ref ext
echo "ok: extension from strain 1 to 2"

# --resume on a finished run changes nothing
before=$(fingerprint ref)
run --out ref --resume > out.txt || fail "resume finished"
grep -q 'already finished' out.txt || fail "finished message: $(cat out.txt)"
[ "$(fingerprint ref)" = "$before" ] || fail "finished run modified by --resume"

# a different config is refused (exit 2), and so is a strain below the one reached
for bad in "shear.rate=2e-3:shear.rate" "system.seed=2:system.seed" \
           "output.trajectory_every=0.5:output.trajectory_every" "shear.strain=1.5:shear.strain = 1.5 is below"; do
  set +e; run --out ref --resume --set "${bad%%:*}" 2> err.txt; rc=$?; set -e
  [ $rc -eq 2 ] || fail "resume with ${bad%%:*}: exit $rc"
  grep -q "${bad#*:}" err.txt || fail "resume with ${bad%%:*}: $(cat err.txt)"
  [ "$(fingerprint ref)" = "$before" ] || fail "refused resume modified the run"
done

# damaged checkpoints are refused with a clear message and left as they are
frac=0.5
for tries in 1 2 3 4 5; do # as in interrupt(): stop the run half-way, earlier if it was too fast
  rm -rf dmg
  set +e; "$SHEARJAM" run run.toml --quiet --out dmg > /dev/null 2>&1 & pid=$!
  sleep "$(mul "$T" "$frac")"; kill -TERM $pid 2> /dev/null; wait $pid; rc=$?; set -e
  [ $rc -eq 0 ] || break
  frac=$(mul "$frac" 0.7)
done
[ $rc -eq 4 ] || fail "dmg: exit $rc after SIGTERM"
cp -a dmg dmg-good
$py - dmg/checkpoint.bin <<'PY'
import sys
p = sys.argv[1]; b = bytearray(open(p, "rb").read()); b[len(b) // 2] ^= 0x01; open(p, "wb").write(b)
PY
before=$(fingerprint dmg)
set +e; run --out dmg --resume 2> err.txt; rc=$?; set -e
[ $rc -eq 2 ] || fail "bit-flipped checkpoint: exit $rc"
grep -q 'checksum mismatch' err.txt || fail "bit flip message: $(cat err.txt)"
[ "$(fingerprint dmg)" = "$before" ] || fail "refused checkpoint was modified"
head -c 1000 dmg-good/checkpoint.bin > dmg/checkpoint.bin
set +e; run --out dmg --resume 2> err.txt; rc=$?; set -e
[ $rc -eq 2 ] && grep -q 'truncated' err.txt || fail "truncated checkpoint: exit $rc, $(cat err.txt)"
cp ref/final.gsd dmg/checkpoint.bin
set +e; run --out dmg --resume 2> err.txt; rc=$?; set -e
[ $rc -eq 2 ] && grep -q 'not a shearjam checkpoint' err.txt || fail "foreign checkpoint: $(cat err.txt)"
# the kept previous checkpoint is a good one
cp dmg-good/checkpoint.bin.prev dmg/checkpoint.bin
run --out dmg --resume > /dev/null || fail "resume from the previous checkpoint"
same ref dmg
echo "ok: damaged checkpoints refused; the previous one resumes exactly"

# a numerical blow-up (time step far too large) names step and strain, exits 3, keeps the
# last good checkpoint loadable
set +e; "$SHEARJAM" run run.toml --quiet --out blow --set integrator.dt=5 --set system.phi=0.9 2> err.txt; rc=$?; set -e
[ $rc -eq 3 ] || fail "blow-up exit $rc: $(cat err.txt)"
grep -q 'step [0-9]*, strain' err.txt || fail "blow-up message: $(cat err.txt)"
[ ! -e blow/summary.json ] || fail "blow-up wrote a summary"
set +e; "$SHEARJAM" run run.toml --quiet --out blow --set integrator.dt=5 --set system.phi=0.9 --resume 2> err2.txt; rc=$?; set -e
[ $rc -eq 3 ] || fail "resumed blow-up: exit $rc $(cat err2.txt)"
echo "ok: blow-up"

# [init] from: a run started from ref's final configuration starts exactly there
"$SHEARJAM" run run.toml --quiet --out from --set init.from=ref/final.gsd --set shear.rate=5e-4 \
  --set shear.strain=0.5 --set shear.discard=0.1 > /dev/null || fail "init.from run"
$py - <<'PY' || fail "init.from start"
import gsd.hoomd, numpy as np
a = gsd.hoomd.open("ref/final.gsd", "rb")[0].log
b = gsd.hoomd.open("from/trajectory.gsd", "rb")[0].log
for k in ["particles/shearjam/x", "particles/shearjam/y", "particles/shearjam/theta", "shearjam/lees_edwards_offset"]:
    assert (np.asarray(a[k]) == np.asarray(b[k])).all(), k
assert b["shearjam/strain"][0] == 0.0
# a file written by another program (HOOMD chunks only, no shearjam log) is read too
f = gsd.hoomd.open("ref/final.gsd", "rb")[0]
g = (getattr(gsd.hoomd, "Frame", None) or gsd.hoomd.Snapshot)()  # Frame from gsd 2.8 on
g.configuration.step = 0
g.configuration.dimensions = 2
g.configuration.box = f.configuration.box
g.particles.N = f.particles.N
g.particles.types = f.particles.types
g.particles.typeid = f.particles.typeid
g.particles.position = f.particles.position
g.particles.orientation = f.particles.orientation
g.particles.type_shapes = f.particles.type_shapes
with gsd.hoomd.open("foreign.gsd", "wb") as out:
    out.append(g)
PY
"$SHEARJAM" run run.toml --quiet --out from2 --set init.from=foreign.gsd --set shear.strain=0.5 \
  --set shear.discard=0.1 > /dev/null || fail "init.from a foreign file"
$py - <<'PY' || fail "init.from foreign start"
import gsd.hoomd, numpy as np
a = gsd.hoomd.open("ref/final.gsd", "rb")[0].log
b = gsd.hoomd.open("from2/trajectory.gsd", "rb")[0].log
L = a["shearjam/L"][0]
for c in "xy":
    d = np.asarray(b[f"particles/shearjam/{c}"]) - np.asarray(a[f"particles/shearjam/{c}"])
    d -= L * np.round(d / L)
    assert np.abs(d).max() < 1e-5 * L, (c, np.abs(d).max())
dt = np.asarray(b["particles/shearjam/theta"]) - np.asarray(a["particles/shearjam/theta"])
dt -= 2 * np.pi * np.round(dt / (2 * np.pi))
assert np.abs(dt).max() < 1e-5, np.abs(dt).max()
PY
set +e; "$SHEARJAM" run run.toml --quiet --out from3 --set init.from=ref/final.gsd --set system.N=64 2> err.txt; rc=$?; set -e
[ $rc -eq 2 ] && grep -q 'init.from = "ref/final.gsd" holds 128 particles but system.N = 64' err.txt \
  || fail "init.from mismatch: exit $rc, $(cat err.txt)"
[ ! -e from3 ] || fail "init.from mismatch created the output directory"
set +e; "$SHEARJAM" run run.toml --quiet --out from4 --set init.from=ref/final.gsd --set system.phi=0.8 2> err.txt; rc=$?; set -e
[ $rc -eq 2 ] && grep -q 'does not match system.phi' err.txt || fail "init.from phi: $(cat err.txt)"
echo "ok: init.from"

# disks: the trajectory describes spheres
"$SHEARJAM" run run.toml --quiet --out disks --set system.alpha=0 --set shear.strain=0.5 \
  --set shear.discard=0.1 > /dev/null || fail "disk run"
$py "$here/check_gsd.py" disks 128 0.0 1.4 1e-3 0.02 0.25 0.5 || fail "disk gsd"
echo "resume: all checks passed"
