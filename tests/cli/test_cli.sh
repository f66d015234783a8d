#!/usr/bin/env bash
# End-to-end test of `shearjam run`: outputs exist and are complete, timeseries.h5 reads back
# with Debian's h5py (final.gsd with python3-gsd) and agrees with summary.json, bad input exits 2 and writes nothing, an
# existing run is not overwritten without --force.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh" "$1"

cat > small.toml <<'TOML'
[system]
N = 64
alpha = 1.0
phi = 0.80
[shear]
rate = 1e-3
strain = 0.5
discard = 0.1
[output]
sample_every = 0.01
TOML

"$SHEARJAM" --version | grep -q '^shearjam ' || fail "--version"
"$SHEARJAM" --help | grep -q 'run' || fail "--help"
"$SHEARJAM" run small.toml --out r1 --quiet > table.txt || fail "run exited $?"
for f in config.toml summary.json timeseries.h5 final.gsd checkpoint.bin; do [ -s "r1/$f" ] || fail "missing r1/$f"; done
grep -q '^p ' table.txt || fail "summary table not printed"
ls r1 | grep -q '\.tmp\.' && fail "temporary file left behind"

$py - <<'PY' || fail "read-back"
import json, h5py, numpy as np
s = json.load(open("r1/summary.json"))
for k in ["p","p_el","p_dis","sigma","sigma_xy","N1","theta_minus_deg","eta","eta_p","mu","J",
          "energy","Z","S2","theta2_deg","rotation_rate",
          "Z_no_rattlers", "rattler_fraction", "Z_side_once", "frac_side_side", "frac_tip_side",
          "frac_tip_tip", "P_side", "C2", "C4", "C6", "theta_c2_deg", "theta_c4_deg",
          "theta_c6_deg", "R_half_pi"]:
    assert set(["mean","err"]) <= set(s["observables"][k]), k
ca = s["contact_angle"]
nb = len(ca["P"])
assert len(ca["theta_edges"]) == nb + 1 and len(ca["R"]) == nb and len(ca["P_err"]) == nb
assert abs(ca["theta_edges"][0]) < 1e-15 and abs(ca["theta_edges"][-1] - np.pi) < 1e-15
g = h5py.File("r1/timeseries.h5", "r")["contact_angle"]
assert np.allclose(g["P"][:], np.array(ca["P"], dtype=float), equal_nan=True)
assert np.allclose(g["theta_edges"][:], ca["theta_edges"])
assert s["strain"]["samples"] == 40, s["strain"]
assert s["config"]["system"]["N"] == 64 and s["config"]["shear"]["discard"] == 0.1
assert s["performance"]["threads"] == 1 and s["performance"]["steps"] == 25000
h = h5py.File("r1/timeseries.h5", "r")
strain = h["strain"][:]
assert len(strain) == 50 and abs(strain[-1] - 0.5) < 1e-12, strain[-1]
assert np.allclose(np.diff(strain), 0.01)
m = strain > 0.1
# p from the averaged tensor equals the mean of the sampled p (p is linear in the tensor)
pm = 0.5 * (h["p_xx"][m] + h["p_yy"][m]).mean()
assert abs(pm - s["observables"]["p"]["mean"]) < 1e-12 * abs(pm), (pm, s["observables"]["p"])
assert np.allclose(h["p"][:], 0.5 * (h["p_xx"][:] + h["p_yy"][:]))
assert np.allclose(h["p_xx"][:], h["p_el_xx"][:] + h["p_dis_xx"][:])
assert abs(h["Z"][m].mean() - s["observables"]["Z"]["mean"]) < 1e-12
import gsd.hoomd
f = gsd.hoomd.open("r1/final.gsd", "rb")[0]
L = f.log["shearjam/L"][0]
assert f.particles.N == 64 and L > 0 and abs(f.log["shearjam/strain"][0] - 0.5) < 1e-12
x = f.log["particles/shearjam/x"]
assert x.shape == (64,) and (x >= 0).all() and (x < L).all()
PY

# pictures of the final configuration and of a trajectory frame
"$SHEARJAM" render r1 -o pic.png > /dev/null || fail "render png"
"$SHEARJAM" render r1 --color stress --forces -o pic.pdf > /dev/null || fail "render pdf"
head -c 8 pic.png | od -An -c | grep -q 'P   N   G' || fail "not a PNG"
head -c 5 pic.pdf | grep -q '%PDF-' || fail "not a PDF"
set +e; "$SHEARJAM" render r1 --color rainbow -o x.png 2> err.txt; rc=$?; set -e
[ $rc -eq 2 ] && grep -q 'allowed: orientation, size, stress' err.txt || fail "render bad color: $rc"

# --set overrides reach the run and the resolved config
"$SHEARJAM" run small.toml --set shear.strain=0.2 --set system.seed=7 --out r2 --quiet > /dev/null
grep -q 'strain = 0.2' r2/config.toml || fail "--set not in resolved config"
grep -q 'seed = 7' r2/config.toml || fail "--set seed"

# bad input: exit 2, one-line message naming the key, nothing written
set +e
"$SHEARJAM" run small.toml --set system.phi=1.5 --out bad 2> err.txt; rc=$?
set -e
[ $rc -eq 2 ] || fail "bad phi exit $rc"
grep -q 'system.phi = 1.5 is out of range' err.txt || fail "message: $(cat err.txt)"
[ "$(wc -l < err.txt)" -eq 1 ] || fail "message not one line"
[ ! -e bad ] || fail "bad input created the output directory"
set +e
"$SHEARJAM" run missing.toml --out bad2 2> err.txt; rc=$?
set -e
[ $rc -eq 2 ] || fail "missing config exit $rc"

# an existing run is never overwritten without --force
before=$(md5sum r1/summary.json)
set +e
"$SHEARJAM" run small.toml --out r1 --quiet 2> err.txt; rc=$?
set -e
[ $rc -eq 2 ] || fail "overwrite exit $rc"
grep -q 'already holds a run' err.txt || fail "overwrite message"
[ "$(md5sum r1/summary.json)" = "$before" ] || fail "existing run modified"
"$SHEARJAM" run small.toml --out r1 --force --quiet > /dev/null || fail "--force"
echo "cli: all checks passed"
