#!/usr/bin/python3
"""The finite-size check of a study: every (alpha, phi, rate) run at more than one N, observables
side by side with the difference in combined errors. Reads points.csv of `shearjam analyze`.
Usage: /usr/bin/python3 scripts/finite_size_table.py ANALYSIS_DIR [KEY,...] > finite-size.md"""
import csv
import math
import os
import sys

an = sys.argv[1]
keys = (sys.argv[2] if len(sys.argv) > 2 else "p,sigma,mu,theta_minus_deg,S2,Z_no_rattlers").split(",")
rows = list(csv.DictReader(open(os.path.join(an, "points.csv"))))
groups = {}
for r in rows:
    groups.setdefault((float(r["alpha"]), float(r["phi"]), float(r["rate"])), []).append(r)
print("| α | φ | γ̇ | " + " | ".join(f"{k}: N = small / large (Δ in σ)" for k in keys) + " |")
print("|---" * (3 + len(keys)) + "|")
for (a, phi, rate), rs in sorted(groups.items()):
    if len({r["N"] for r in rs}) < 2:
        continue
    rs = sorted(rs, key=lambda r: int(r["N"]))
    lo, hi = rs[0], rs[-1]
    cells = []
    for k in keys:
        m1, e1, m2, e2 = (float(lo[k]), float(lo[k + "_err"]), float(hi[k]), float(hi[k + "_err"]))
        cells.append(f"{m1:.4g} / {m2:.4g} ({(m2 - m1) / math.hypot(e1, e2):+.1f})")
    print(f"| {a:g} | {phi:g} | {rate:g} (N = {lo['N']}, {hi['N']}; runs {lo['runs']}, {hi['runs']}) | " + " | ".join(cells) + " |")
