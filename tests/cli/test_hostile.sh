#!/usr/bin/env bash
# The cases of the hostile probe (issue 14), each reproduced end to end: a full disk, two
# processes in one directory, a closed terminal or stderr, absurd numbers, damaged files.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh" "$1"

cat > small.toml <<'TOML'
[system]
N = 64
alpha = 1.0
phi = 0.80
[shear]
rate = 1e-3
strain = 6.0
discard = 1.0
[output]
checkpoint_every = 0.05
trajectory_every = 1.0
TOML
"$SHEARJAM" run small.toml --out ref --quiet > /dev/null || fail "reference run"

# 1. Disk full: exit 1 with one line naming the file and the OS error, earlier files intact,
#    and --resume exact once there is room. A small tmpfs in a private mount namespace (root,
#    or an unprivileged user namespace); else a file-size limit (EFBIG instead of ENOSPC).
cat > full.sh <<'SH'
set -u
mnt="$1" size="$2"
mkdir -p "$mnt"
mount -t tmpfs -o size="$size" tmpfs "$mnt" || exit 99
set +e
"$SHEARJAM" run small.toml --out "$mnt/r" --quiet > /dev/null 2> "err-$size.txt"
echo $? > "rc-$size.txt"
cp -a "$mnt/r" "kept-$size"
SH
mode=tmpfs
for size in 300k 900k 2m; do  # 900k: the checkpoint write is the one that fails
  if ! unshare -m bash full.sh "$PWD/mnt-$size" "$size" 2> /dev/null &&
     ! unshare -rm bash full.sh "$PWD/mnt-$size" "$size" 2> /dev/null; then
    mode=ulimit
    (mkdir -p "ulim-$size" && cd "ulim-$size" && ulimit -f "${size%k}" 2> /dev/null; trap '' XFSZ
     set +e; "$SHEARJAM" run ../small.toml --out r --quiet > /dev/null 2> "../err-$size.txt"; echo $? > "../rc-$size.txt")
    cp -a "ulim-$size/r" "kept-$size"
  fi
  rc=$(cat "rc-$size.txt")
  [ "$rc" -eq 1 ] || fail "disk full ($mode, $size): exit $rc: $(cat "err-$size.txt")"
  [ "$(wc -l < "err-$size.txt")" -eq 1 ] || fail "disk full ($size): not one line: $(head -c 600 "err-$size.txt")"
  grep -Eq "cannot (write|create) .*(No space left on device|File too large)" "err-$size.txt" \
    || fail "disk full ($size): message $(cat "err-$size.txt")"
  ! ls "kept-$size" | grep -q '\.tmp\.' || fail "disk full ($size): temporary files left: $(ls "kept-$size")"
  if [ -e "kept-$size/timeseries.h5" ]; then
    $py -c "import h5py, sys; h5py.File(sys.argv[1], 'r')['p'][:]" "kept-$size/timeseries.h5" \
      || fail "disk full ($size): timeseries.h5 left unreadable"
  fi
  "$SHEARJAM" run small.toml --out "kept-$size" --resume --quiet > /dev/null 2> err.txt || fail "resume after disk full: $(cat err.txt)"
  $py "$here/compare_runs.py" ref "kept-$size" || fail "disk full ($size): resumed run differs from the reference"
done
echo "ok: disk full ($mode)"

# 2. One process per directory; a killed holder leaves no stale lock.
cat > long.toml <<'TOML'
[system]
N = 256
alpha = 1.0
phi = 0.80
[shear]
rate = 1e-3
strain = 400.0
discard = 1.0
TOML
"$SHEARJAM" run long.toml --out live --quiet > /dev/null 2>&1 & live=$!
for i in $(seq 100); do [ -e live/checkpoint.bin ] && break; sleep 0.05; done
for args in "run long.toml --out live" "run long.toml --out live --resume" \
            "run long.toml --out live --resume --set shear.strain=500" "run long.toml --out live --force"; do
  set +e; "$SHEARJAM" $args --quiet > /dev/null 2> err.txt; rc=$?; set -e
  [ $rc -eq 2 ] && grep -q "another shearjam process is writing there (run on host .*, pid $live)" err.txt \
    || fail "second process ($args): exit $rc: $(cat err.txt)"
done
mkdir -p swp
printf '[system]\nN = 64\n[shear]\nrate = 1e-3\nstrain = 0.1\ndiscard = 0.05\n[sweep]\n"system.seed" = [1]\n' > plan.toml
(exec 9> swp/.shearjam.lock && flock 9 && sleep 3) & holder=$!
sleep 0.5
set +e; "$SHEARJAM" sweep plan.toml --out swp --quiet 2> err.txt; rc=$?; set -e
[ $rc -eq 2 ] && grep -q "another shearjam process" err.txt || fail "second sweep: exit $rc: $(cat err.txt)"
set +e; "$SHEARJAM" analyze ref --out swp --no-figures 2> err.txt; rc=$?; set -e
[ $rc -eq 2 ] && grep -q "another shearjam process" err.txt || fail "analyze into a locked directory: $rc $(cat err.txt)"
wait $holder
kill -9 $live; wait $live 2> /dev/null || true
"$SHEARJAM" run long.toml --out live --resume --set shear.strain=0.5 --quiet > /dev/null 2> err.txt \
  && fail "a shorter strain than reached must be refused" || true
grep -q "another shearjam" err.txt && fail "stale lock after kill -9: $(cat err.txt)"
echo "ok: directory locks"

# 3. SIGHUP checkpoints like SIGTERM (exit 4); a closed stderr never stops a run.
"$SHEARJAM" run long.toml --out hup --quiet > /dev/null 2>&1 & pid=$!
for i in $(seq 100); do [ -e hup/checkpoint.bin ] && break; sleep 0.05; done
sleep 0.3
kill -HUP $pid
set +e; wait $pid; rc=$?; set -e
[ $rc -eq 4 ] || fail "SIGHUP: exit $rc (expected 4: checkpoint written)"
"$SHEARJAM" run small.toml --out pipe 2>&1 > /dev/null | true
[ -s pipe/summary.json ] && [ -s pipe/final.gsd ] || fail "a closed stderr stopped the run: $(ls pipe)"
"$SHEARJAM" run small.toml --out pipe2 --set output.checkpoint_every=600 2>&1 > /dev/null | head -c 1 > /dev/null
[ -s pipe2/summary.json ] || fail "a reader that left early stopped the run"
$py "$here/compare_runs.py" ref pipe || fail "run with a closed stderr differs"
echo "ok: SIGHUP and closed stderr"

# 4. render: non-finite coordinates and absurd boxes are one-line errors, not crashes.
cp -a ref bad
$py - <<'PY' || fail "damaging the GSD file"
import struct, numpy as np
path = "bad/final.gsd"
data = bytearray(open(path, "rb").read())
x = np.array(__import__("gsd.hoomd", fromlist=["hoomd"]).open(path, "rb")[0].log["particles/shearjam/x"])
off = bytes(data).find(x.tobytes()[:16])
assert off > 0
data[off + 8 * 3: off + 8 * 4] = struct.pack("<d", float("nan"))
open(path, "wb").write(data)
PY
for extra in "" "--color stress" "--forces"; do
  set +e; "$SHEARJAM" render bad $extra -o bad.png 2> err.txt; rc=$?; set -e
  [ $rc -eq 2 ] && [ "$(wc -l < err.txt)" -eq 1 ] || fail "render non-finite ($extra): exit $rc: $(cat err.txt)"
  grep -Eq "fails its CRC-32|particle 3 has a non-finite x" err.txt || fail "render message: $(cat err.txt)"
done
for w in 0 100000; do
  set +e; "$SHEARJAM" render ref --width $w -o w.png 2> err.txt; rc=$?; set -e
  [ $rc -eq 2 ] && grep -q -- "--width $w (allowed: 16 to 16384 pixels)" err.txt || fail "render --width $w: $rc $(cat err.txt)"
done
# a file from another writer (no CRC) with a box side of -5, NaN, 0 or 1e300
mkdir -p foreign
cp ref/config.toml foreign/
for L in -5 nan 0 1e300; do
  $py - "$L" <<'PY' || fail "writing a foreign GSD file"
import sys, gsd.hoomd, numpy as np
f = (getattr(gsd.hoomd, "Frame", None) or gsd.hoomd.Snapshot)()  # Frame from gsd 2.8 on
f.particles.N = 64
f.particles.types = ["small", "big"]
f.particles.typeid = np.array([0] * 32 + [1] * 32, dtype=np.uint32)
f.particles.position = np.random.default_rng(1).uniform(-3, 3, (64, 3)).astype(np.float32)
f.particles.position[:, 2] = 0
L = float(sys.argv[1])
f.configuration.box = [L, L, 0, 0, 0, 0]
with gsd.hoomd.open("foreign/final.gsd", "wb") as t:
    t.append(f)
PY
  set +e; "$SHEARJAM" render foreign -o f.png 2> err.txt; rc=$?; set -e
  [ $rc -eq 2 ] && [ "$(wc -l < err.txt)" -eq 1 ] && grep -Eq "box (side .* is not a positive finite number|is not square)" err.txt \
    || fail "render box $L: $rc $(cat err.txt)"
done
echo "ok: render refuses damaged files"

# 5. GSD bit flips in the exact state are caught by the CRC (init.from refuses the file).
flipped=0
for k in $(seq 25); do
  cp ref/final.gsd flip.gsd
  $py - "$k" <<'PY'
import sys, random, gsd.hoomd, numpy as np
path = "flip.gsd"
data = bytearray(open(path, "rb").read())
log = gsd.hoomd.open(path, "rb")[0].log
rng = random.Random(int(sys.argv[1]))
key = rng.choice(["particles/shearjam/x", "particles/shearjam/y", "particles/shearjam/theta"])
v = np.array(log[key])
off = bytes(data).find(v.tobytes())
assert off > 0
data[off + rng.randrange(len(v) * 8)] ^= 1 << rng.randrange(8)
open(path, "wb").write(data)
PY
  set +e; "$SHEARJAM" run small.toml --set init.from=flip.gsd --out "flip$k" --quiet > /dev/null 2> err.txt; rc=$?; set -e
  [ $rc -eq 2 ] && grep -q "fails its CRC-32" err.txt || fail "bit flip $k accepted: exit $rc $(cat err.txt)"
  [ ! -e "flip$k" ] || fail "bit flip $k: output directory created"
  flipped=$((flipped + 1))
done
echo "ok: $flipped of 25 bit flips in the exact state detected"

# 6. Bad input that used to start, hang or mislead.
mkdir -p somedir
set +e; "$SHEARJAM" run somedir --out o 2> err.txt; rc=$?; set -e
[ $rc -eq 2 ] && grep -q "somedir is a directory" err.txt && [ ! -e o ] || fail "directory as CONFIG: $rc $(cat err.txt)"
mkfifo fifo.gsd
set +e; timeout 10 "$SHEARJAM" run small.toml --set init.from=fifo.gsd --out o 2> err.txt; rc=$?; set -e
[ $rc -eq 2 ] && grep -q "is not a regular file" err.txt || fail "FIFO init.from: $rc $(cat err.txt)"
set +e; "$SHEARJAM" run small.toml --set $'system.N=32\nphi=0.5' --out o 2> err.txt; rc=$?; set -e
[ $rc -eq 2 ] && grep -q "holds a line break" err.txt || fail "--set with a newline: $rc $(cat err.txt)"
"$SHEARJAM" run small.toml --set output.dir=2024-01-01 --set shear.strain=0.1 --set shear.discard=0.05 --set output.trajectory_every=0 --quiet > /dev/null \
  || fail "--set output.dir=2024-01-01"
[ -s 2024-01-01/summary.json ] || fail "output.dir=2024-01-01 not taken as the text"
printf '[system]\nN = 64\n[shear]\nrate = 1e-3\nstrain = 0.1\ndiscard = 0.05\n[sweep]\n"system.seed" = {start = 1, stop = 3, step = 1}\n' > seeds.toml
"$SHEARJAM" sweep seeds.toml --out seeds --dry-run > out.txt || fail "integer range of seeds"
grep -q "seeds/seed=3" out.txt || fail "integer range names: $(cat out.txt)"
printf '[system]\nN = 64\n[sweep]\n"system.seed" = {start = 1, stop = 1000, step = 1}\n"shear.rate" = {start = 1e-4, stop = 1e-3, step = 1e-6}\n"system.phi" = {start = 0.5, stop = 0.9, step = 0.001}\n' > huge.toml
set +e; timeout 10 "$SHEARJAM" sweep huge.toml --dry-run > /dev/null 2> err.txt; rc=$?; set -e
[ $rc -eq 2 ] && grep -q "points (allowed: at most 100000" err.txt || fail "a plan of 3.6e8 points: $rc $(cat err.txt)"
# analyze: summaries with impossible values are named and left out
mkdir -p weird/a weird/b
$py - <<'PY'
import json
s = json.load(open("ref/summary.json"))
s["config"]["shear"]["rate"] = 0
json.dump(s, open("weird/a/summary.json", "w"))
s["config"]["shear"]["rate"] = 1e-3
s["config"]["system"]["N"] = 1e30
json.dump(s, open("weird/b/summary.json", "w"))
PY
cp -a ref weird/c
"$SHEARJAM" analyze weird --out an --no-figures > /dev/null 2> err.txt || fail "analyze weird: $(cat err.txt)"
grep -q "weird/a: summary.json has config.shear.rate = 0 (allowed: > 0), left out" err.txt || fail "rate 0: $(cat err.txt)"
grep -q "weird/b: summary.json has config.system.N = 1e+30" err.txt || fail "N 1e30: $(cat err.txt)"
[ "$($py -c "import csv; print(len(list(csv.DictReader(open('an/runs.csv')))))")" = 1 ] || fail "runs.csv rows"
echo "hostile: all checks passed"
