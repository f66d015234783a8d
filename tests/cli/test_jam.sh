#!/usr/bin/env bash
# `shearjam jam` end to end: the summary's jamming block (the names other tools read), the
# isostatic count of a jammed disk packing, final.gsd as the init.from of a shear run (steady,
# and pure shear with its rectangular box), SIGTERM
# and --resume giving the uninterrupted result bit for bit, a finished run left alone, the
# "rate" protocol, an occupied directory refused, and a hypostatic rod packing (endpoint law).
source "$(dirname "${BASH_SOURCE[0]}")/common.sh" "$1"

printf '[system]\nN = 128\nalpha = 0.0\nseed = 4\n[jam]\nphi_init = 0.75\n' > disks.toml
"$SHEARJAM" jam disks.toml --out d --quiet > out.txt || fail "jam run"
grep -q "^phi_J 0.8" out.txt || fail "no phi_J line: $(cat out.txt)"
$py - d/summary.json <<'PY' || fail "jamming block"
import json, sys
s = json.load(open(sys.argv[1]))
j = s["jamming"]
for k in ["phi_J", "Z_J", "Z_J_side_once", "rattler_fraction", "frac_side_side", "frac_tip_side",
          "frac_tip_tip", "S2", "iterations", "residual_force", "energy_per_particle", "converged"]:
    assert k in j, k
assert j["converged"] and j["protocol"] == "quasistatic"
assert 0.80 < j["phi_J"] < 0.87, j["phi_J"]
cfg = s["config"]["jam"]
assert cfg["energy_low"] <= j["energy_per_particle"] <= cfg["energy_high"]
assert j["residual_force"] < cfg["force_tol"]
# isostatic: a rigid periodic disk packing of N' non-rattlers has at least 2 (N' - 1) + 1
# contacts (O'Hern et al. 2003); at the onset it has exactly that, or a contact more
n = 128 * (1 - j["rattler_fraction"])
nc = j["Z_J"] * n / 2
assert abs(n - round(n)) < 1e-9 and abs(nc - round(nc)) < 1e-9
assert 2 * (round(n) - 1) + 1 <= round(nc) <= 2 * round(n) + 1, (n, nc)
assert j["Z_J"] == j["Z_J_side_once"] and j["frac_tip_tip"] == 1.0  # disks: one contact type
print(f"{s['jamming']['phi_J']:.17g}", file=open("phiJ.txt", "w"))
PY

# the jammed packing starts a shear run at its own packing fraction
printf '[system]\nN = 128\nalpha = 0.0\nphi = %s\n[shear]\nrate = 1e-3\nstrain = 0.05\ndiscard = 0.0\n[init]\nfrom = "d/final.gsd"\n' \
  "$(cat phiJ.txt)" > shear.toml
"$SHEARJAM" run shear.toml --out s --quiet > /dev/null || fail "shear run from the jammed packing"

# and a pure-shear run (extension along x to Hencky strain 0.5): the box turns rectangular,
# Lx / Ly = e^1 in final.gsd, the least compressive stress along the extension axis; that frame
# is refused as a starting point (not square), and a strain beyond the box is refused in one
# line naming shear.strain
sed 's/^rate = 1e-3$/protocol = "pure"\nrate = 1e-3/; s/^strain = 0.05$/strain = 0.5/' shear.toml > pure.toml
grep -q 'protocol = "pure"' pure.toml || fail "pure.toml"
"$SHEARJAM" run pure.toml --out pure --quiet > /dev/null || fail "pure-shear run from the jammed packing"
$py - pure <<'PY' || fail "pure-shear outputs"
import json, sys, math, gsd.hoomd
s = json.load(open(sys.argv[1] + "/summary.json"))
assert s["config"]["shear"]["protocol"] == "pure"
assert abs(s["strain"]["total"] - 0.5) < 1e-12, s["strain"]
o = s["observables"]
assert abs(o["theta_minus_deg"]["mean"]) < 10.0, o["theta_minus_deg"]
assert o["p"]["mean"] > 0
with gsd.hoomd.open(sys.argv[1] + "/final.gsd", "rb") as t:
    box = t[-1].configuration.box
assert abs(box[0] / box[1] - math.e) < 1e-5, box
assert box[3] == 0.0
PY
printf '[system]\nN = 128\nalpha = 0.0\nphi = %s\n[init]\nfrom = "pure/final.gsd"\n' "$(cat phiJ.txt)" > frompure.toml
set +e
"$SHEARJAM" run frompure.toml --out fp --quiet 2> err.txt; rc=$?
"$SHEARJAM" run pure.toml --out far --set shear.strain=3 --quiet 2> err2.txt; rc2=$?
set -e
[ $rc -eq 2 ] && [ "$(wc -l < err.txt)" -eq 1 ] && grep -q "not square" err.txt \
  || fail "init.from a rectangular box: exit $rc, $(cat err.txt)"
[ $rc2 -eq 2 ] && [ "$(wc -l < err2.txt)" -eq 1 ] && grep -q "shear.strain = 3 is out of range" err2.txt \
  || fail "pure shear beyond the box: exit $rc2, $(cat err2.txt)"
[ ! -e far ] || fail "a refused run left a directory"

# finished: --resume changes nothing
before=$(fingerprint d)
"$SHEARJAM" jam disks.toml --out d --resume --quiet > out2.txt || fail "resume of a finished run"
grep -q "already finished" out2.txt || fail "no 'already finished': $(cat out2.txt)"
[ "$(fingerprint d)" = "$before" ] || fail "resume of a finished run changed files"
set +e
"$SHEARJAM" jam disks.toml --out d --quiet 2> err.txt
rc=$?
set -e
[ $rc -eq 2 ] && grep -q "already holds a run" err.txt || fail "occupied directory: exit $rc, $(cat err.txt)"

# interrupted and resumed (checkpoints at every minimisation, and from inside one: the FIRE
# state, so that the interrupted minimisation continues) = uninterrupted, bit for bit
printf '[system]\nN = 512\nalpha = 0.0\nseed = 2\n[jam]\nphi_init = 0.78\n[output]\ncheckpoint_every = 0.001\n' > big.toml
"$SHEARJAM" jam big.toml --out full --quiet > /dev/null || fail "uninterrupted jam"
"$SHEARJAM" jam big.toml --out cut --quiet > /dev/null 2> cut.err &
pid=$!
sleep 0.5
kill -TERM $pid
set +e
wait $pid
rc=$?
set -e
if [ $rc -eq 4 ]; then
  grep -q "checkpoint written" cut.err || fail "no checkpoint message: $(cat cut.err)"
  grep -q '"fire"' cut/jam-state.json \
    || echo "note: SIGTERM fell between two minimisations; the FIRE state was not exercised" >&2
  "$SHEARJAM" jam big.toml --out cut --resume --quiet > /dev/null || fail "resume"
else
  echo "note: the compression finished before SIGTERM (exit $rc); resume not exercised" >&2
fi
$py - full/summary.json cut/summary.json <<'PY' || fail "resumed compression differs"
import json, sys
a, b = (json.load(open(f))["jamming"] for f in sys.argv[1:3])
assert a == b, [k for k in a if a[k] != b.get(k)]
PY
cmp full/final.gsd cut/final.gsd || fail "final.gsd differs after resume"

# "rate": compression in the model's dynamics, then the bisection
printf '[system]\nN = 64\nalpha = 0.0\nseed = 1\n[jam]\nprotocol = "rate"\nphi_init = 0.7\nrate = 1e-3\npressure = 1e-3\n' > rate.toml
"$SHEARJAM" jam rate.toml --out r --quiet > /dev/null || fail "rate protocol"
$py - r/summary.json <<'PY' || fail "rate block"
import json, sys
j = json.load(open(sys.argv[1]))["jamming"]
rc = j["rate_compression"]
assert rc["reached"] and rc["pressure"] > 1e-3 and rc["steps"] > 0 and 0.7 < rc["phi"] < 0.9, rc
assert j["converged"] and 0.78 < j["phi_J"] < 0.88, j
PY
# a sweep of compressions: [sweep] command = "jam"; a re-run finds them done
printf '[system]\nN = 64\nalpha = 0.0\n[jam]\nphi_init = 0.75\n[sweep]\ncommand = "jam"\n"system.seed" = [1, 2]\n' > plan.toml
"$SHEARJAM" sweep plan.toml --out sw --jobs 2 --quiet > sw.txt 2>&1 || fail "jam sweep: $(cat sw.txt)"
for s in 1 2; do grep -q '"jamming"' "sw/seed=$s/summary.json" || fail "sweep point seed=$s"; done
"$SHEARJAM" sweep plan.toml --out sw --jobs 2 --dry-run > dry.txt 2>&1 || fail "dry run"
grep -q "done" dry.txt && ! grep -q " new" dry.txt || fail "re-run of a finished jam sweep: $(cat dry.txt)"
printf '[system]\nN = 64\n[init]\nfrom = "previous"\n[sweep]\ncommand = "jam"\n"system.seed" = [1, 2]\n' > badplan.toml
set +e
"$SHEARJAM" sweep badplan.toml --out bad --quiet 2> bad.txt
rc=$?
set -e
[ $rc -eq 2 ] && grep -q "a jam sweep starts every point" bad.txt || fail "init previous in a jam sweep: exit $rc $(cat bad.txt)"

# the analysis reads compressions beside shear runs: jamming.csv, fits.json "compression", the
# crosses in Figs. 9, 17, 18, the report's table
"$SHEARJAM" analyze d full cut r s --out an > an.txt 2>&1 || fail "analyze: $(cat an.txt)"
[ -f an/fig_09_phi_J.png ] && [ -f an/fig_17_Z_J.png ] && [ -f an/fig_18_contact_types.png ] || fail "figures: $(ls an)"
grep -q "Compression-driven jamming" an/report.md || fail "report lacks the compression table"
$py - an <<'PY' || fail "compression analysis"
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1] + "/jamming.csv")))
assert len(rows) == 4, rows
comp = {(e["N"], e["protocol"]): e for e in json.load(open(sys.argv[1] + "/fits.json"))["compression"]}
assert set(comp) == {(128, "quasistatic"), (512, "quasistatic"), (64, "rate")}, comp.keys()
two = comp[(512, "quasistatic")]  # the same compression twice (interrupted and not): sd 0
assert two["runs"] == 2 and two["phi_J"]["sd"] == 0 and two["phi_J"]["err"] == 0
assert comp[(128, "quasistatic")]["phi_J"]["err"] is None  # one run: no error claimed
PY
# rods: the tip-to-spine minimiser law brings an alpha = 1 packing to rest in the window (a few
# seconds); it is hypostatic, Z_J < 6, and its contacts are the paper's law's
printf '[system]\nN = 64\nalpha = 1.0\nseed = 1\n[jam]\nphi_init = 0.75\n' > rods.toml
"$SHEARJAM" jam rods.toml --out rods --quiet > rods.txt || fail "rod jam run: $(cat rods.txt)"
$py - rods/summary.json <<'PY' || fail "rod jamming block"
import json, sys
s = json.load(open(sys.argv[1]))
j, cfg = s["jamming"], s["config"]["jam"]
assert j["converged"] and j["contact_law"] == "endpoints" == cfg["contact_law"], j["status"]
assert cfg["energy_low"] <= j["minimised_energy_per_particle"] <= cfg["energy_high"]
assert j["residual_force"] < cfg["force_tol"]
assert 0.85 < j["phi_J"] < 0.92, j["phi_J"]
assert 4.0 < j["Z_J"] < 6.0, j["Z_J"]  # hypostatic (Z_iso = 6), side-side counted twice
assert j["Z_J_side_once"] < j["Z_J"] and j["frac_side_side"] > 0
# the paper's law at the same packing: the same contacts, an energy of the same order
assert 0.1 < j["energy_per_particle"] / j["minimised_energy_per_particle"] <= 1.0
PY

echo "jam: all checks passed"
