#!/usr/bin/python3
"""Are the error bars honest? For every state point run with several seeds: the standard
deviation of the seeds' means against the errors each run reports, and chi2/dof of the means
about their weighted mean (about 1 when the errors are right; 2.0 means the scatter is ~1.4x
the errors). Long-lived states (alpha = 4 at N = 256) show up as chi2/dof >> 1.

Usage: /usr/bin/python3 scripts/seed_check.py ANALYSIS_DIR [KEY,...] > seeds.md
(reads runs.csv of `shearjam analyze`)."""
import csv
import math
import os
import sys

import numpy as np

an = sys.argv[1]
keys = (sys.argv[2] if len(sys.argv) > 2 else "p,sigma,mu,S2,Z_no_rattlers").split(",")
rows = list(csv.DictReader(open(os.path.join(an, "runs.csv"))))
groups = {}
for r in rows:
    groups.setdefault((float(r["alpha"]), int(r["N"]), float(r["phi"]), float(r["rate"])), []).append(r)
multi = {k: v for k, v in sorted(groups.items()) if len(v) > 1}
print("| α | N | φ | γ̇ | seeds | " + " | ".join(f"{k}: sd of means / mean err (χ²/dof)" for k in keys) + " |")
print("|---" * (5 + len(keys)) + "|")
total = {k: [0.0, 0] for k in keys}
for (a, n, phi, rate), rs in multi.items():
    cells = []
    for k in keys:
        m = np.array([float(r[k]) for r in rs])
        e = np.array([float(r[k + "_err"]) for r in rs])
        w = 1 / e**2
        mw = (w * m).sum() / w.sum()
        chi2 = float((((m - mw) / e) ** 2).sum())
        total[k][0] += chi2
        total[k][1] += len(m) - 1
        cells.append(f"{np.std(m, ddof=1):.3g} / {e.mean():.3g} ({chi2 / (len(m) - 1):.2f})")
    print(f"| {a:g} | {n} | {phi:g} | {rate:g} | {len(rs)} | " + " | ".join(cells) + " |")
print("| all | | | | | " + " | ".join(f"χ²/dof = {c / d:.2f} ({d} dof)" if d else "—" for c, d in total.values()) + " |")
