#!/usr/bin/env bash
# `shearjam analyze` end to end on synthetic run directories (make_synthetic_runs.py): damaged
# and unfinished runs reported by path and skipped, duplicates combined, fits.json with the
# documented keys, every figure the data allow written as a valid PNG and PDF.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh" "$1"

$py "$here/make_synthetic_runs.py" runs > /dev/null
cat > analysis.toml <<'TOML'
[herschel_bulkley]
rate_max = 1e-4
[scaling]
alpha = [4.0]
phi_min = 0.88
phi_max = 0.911
rate_max = [1e-4, 6e-5, 4e-5]
order = 4
TOML
"$SHEARJAM" analyze runs --out out --config analysis.toml > out.txt 2> err.txt || fail "analyze: $(cat err.txt)"
for d in running truncated nokeys; do
  grep -q "warning: runs/bad/$d: " err.txt || fail "no warning for $d: $(cat err.txt)"
done
$py - <<'PY' || fail "outputs"
import csv, json
runs = list(csv.DictReader(open("out/runs.csv")))
points = list(csv.DictReader(open("out/points.csv")))
assert len(runs) == 45 + 40 + 1, len(runs)
assert len(points) == 45 + 40, len(points)
dup = [p for p in points if p["alpha"] == "1" and p["phi"] == "0.9" and p["rate"] == "1e-05"]
assert len(dup) == 1 and dup[0]["runs"] == "2", dup
for k in ["alpha", "phi", "rate", "N", "strain_averaged", "p", "p_err", "Z_no_rattlers_err"]:
    assert k in runs[0], k
f = json.load(open("out/fits.json"))
hb = f["herschel_bulkley"]
assert hb and all(e["y0"] >= 0 for e in hb)
for k in ["alpha", "phi", "quantity", "y0", "y0_err", "c", "c_err", "n", "n_err", "chi2_dof", "points"]:
    assert k in hb[0], k
power = [e for e in f["phi_J"] if e["alpha"] == 1.0 and e["quantity"] == "p" and e["method"] == "power"]
assert power and abs(power[0]["phi_J"] - 0.88) < 3 * power[0]["phi_J_err"] + 1e-3, power
for k in ["phi_J", "phi_J_err", "exponent", "exponent_err", "chi2_dof"]:
    assert k in power[0], k
assert [e for e in f["phi_J"] if e["method"] == "quadratic"]
sc = [e for e in f["scaling"] if e["status"] == "ok"]
assert len(sc) >= 2, f["scaling"]
for k in ["alpha", "rate_max", "phi_J", "phi_J_err", "beta", "beta_err", "y", "y_err", "q", "q_err",
          "one_over_znu", "one_over_znu_err", "chi2_dof", "points"]:
    assert k in sc[0], k
top = [e for e in sc if e["rate_max"] == 1e-4][0]
assert abs(top["phi_J"] - 0.9058) < 2 * top["phi_J_err"], top
assert f["collapse"] and f["collapse"][0]["points"]
zj = f["Z_J"]
assert zj and {"alpha", "rate", "phi_J", "Z_J", "Z_J_err", "frac_side_side"} <= set(zj[0]), zj
PY
expect="04_theta_minus 05_p_eta_p_alpha1 05_p_eta_p_alpha4 06_scaling_alpha4 07_hb_alpha1 08_p0_n
09_phi_J 10_sigma0_n 11_mu_alpha4 12_14_viscosity_friction 15_mu_J 16_Z_alpha1 17_Z_J
18_contact_types 20_21_P_theta_alpha4 22_25_P_R_by_alpha 23_Cm_alpha1 24_C2_by_alpha"
for f in $expect; do
  [ -s "out/fig_$f.png" ] || fail "missing fig_$f.png"
  head -c 8 "out/fig_$f.png" | od -An -c | grep -q 'P   N   G' || fail "fig_$f.png is not a PNG"
  head -c 5 "out/fig_$f.pdf" | grep -q '%PDF-' || fail "fig_$f.pdf is not a PDF"
done
$py -c "import matplotlib.image as m; a = m.imread('out/fig_06_scaling_alpha4.png'); assert a.shape[0] > 300 and a.shape[1] > 1000, a.shape" \
  || fail "figure does not decode"

# report.md: the tables with errors, what the phi_J fits left out, every figure by relative path
$py - <<'PY' || fail "report.md"
import json, os, re
r = open("out/report.md").read()
f = json.load(open("out/fits.json"))
for h in ["## φ_J from the yield stresses", "## Herschel–Bulkley fits", "## Critical scaling", "## Z_J",
          "## State points", "## Figures"]:
    assert h in r, h
power = [e for e in f["phi_J"] if e["alpha"] == 1.0 and e["quantity"] == "p" and e["method"] == "power"][0]
assert power["N"] == 1024 and power["status"] == "ok" and power["used"], power
assert re.search(r"\| 1 \| 1024 \| p₀ \| power \| 0\.8[78]\d* ± 0\.\d+ \|", r), "phi_J row"
figs = re.findall(r"!\[[^]]*\]\(([^)]+)\)", r)
assert len(figs) >= 18 and all(os.path.exists(os.path.join("out", p)) for p in figs), figs
table = r.split("## State points")[1].split("##")[0]
assert len(re.findall(r"^\| 4 \| 1024 \| 0\.\d{4} \|", table, re.M)) == 45, "state point rows"
PY

# bad analysis config and nothing to analyse
printf '[scaling]\norder = 12\n' > bad.toml
set +e; "$SHEARJAM" analyze runs --out out2 --config bad.toml 2> err.txt; rc=$?; set -e
[ $rc -eq 2 ] && grep -q 'scaling.order must be in 0..8' err.txt || fail "bad config: $rc $(cat err.txt)"
# runs at two time steps of one (alpha, N) are combined, with a warning
mkdir -p dtmix/a dtmix/b
# (sed reads all of sort's output; head -1 may exit first, and pipefail then ends the script silently)
first=$(find runs -name summary.json | sort | sed -n 1p)
cp "$first" dtmix/a/summary.json
$py -c "import json, sys; s = json.load(open(sys.argv[1])); s['config'].setdefault('integrator', {})['dt'] = 0.04; json.dump(s, open('dtmix/b/summary.json', 'w'))" "$first"
"$SHEARJAM" analyze dtmix --out dtout --no-figures > /dev/null 2> err.txt || fail "analyze dtmix: $(cat err.txt)"
grep -q "runs at 2 time steps (integrator.dt = 0.02, 0.04) are combined" err.txt || fail "no time-step warning: $(cat err.txt)"

# zero runs and a typo are errors that write nothing; an earlier analysis stays as it was
mkdir -p empty
set +e; "$SHEARJAM" analyze empty --out out3 2> err.txt; rc=$?; set -e
[ $rc -eq 2 ] && grep -q 'no finished run' err.txt && [ ! -e out3 ] || fail "empty input: $rc $(cat err.txt)"
before=$(fingerprint out)
for typo in /nonexistnt_typo 'runs/nothing*'; do
  set +e; "$SHEARJAM" analyze "$typo" --out out 2> err.txt; rc=$?; set -e
  [ $rc -eq 2 ] && [ "$(wc -l < err.txt)" -eq 1 ] && grep -q "$typo.*nothing written" err.txt \
    || fail "typo $typo: $rc $(cat err.txt)"
done
[ "$(fingerprint out)" = "$before" ] || fail "a typo changed the earlier analysis"
echo "analyze: all checks passed"
