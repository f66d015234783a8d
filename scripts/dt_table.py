#!/usr/bin/python3
"""The time-step table of a study: runs that differ only in integrator.dt, grouped by state
point (alpha, phi, rate, N). For each observable and dt: the mean ± error, and its deviation
from the dt -> 0 limit in combined errors. The limit is the weighted linear fit
O(dt) = O_0 + b dt over all dt (Heun is first order for rods where side-side contacts chatter
between tips; see the README's note on Heun's order), with its error from the fit.

Usage: /usr/bin/python3 scripts/dt_table.py RUN_DIR... > dt.md"""
import glob
import json
import math
import os
import sys

import numpy as np

KEYS = ["p", "sigma", "mu", "theta_minus_deg", "S2", "Z", "energy"]


def load(args):
    runs = []
    for a in args:
        for f in sorted(glob.glob(os.path.join(a, "**", "summary.json"), recursive=True)):
            s = json.load(open(f))
            c = s["config"]
            key = (c["system"]["alpha"], c["system"]["phi"], c["shear"]["rate"], c["system"]["N"])
            runs.append((key, c["integrator"]["dt"], s))
    return runs


def limit(dts, means, errs):
    """Weighted linear fit y = a + b dt: returns a, its error."""
    w = 1.0 / np.asarray(errs) ** 2
    A = np.vstack([np.ones(len(dts)), dts]).T
    cov = np.linalg.inv(A.T @ (A * w[:, None]))
    a, _ = cov @ (A.T @ (w * np.asarray(means)))
    return a, math.sqrt(cov[0, 0])


def main():
    runs = load(sys.argv[1:])
    groups = {}
    for key, dt, s in runs:
        groups.setdefault(key, []).append((dt, s))
    for (alpha, phi, rate, n), rs in sorted(groups.items()):
        rs.sort(key=lambda r: r[0])
        print(f"### α = {alpha:g}, φ = {phi:g}, γ̇ = {rate:g}, N = {n}\n")
        print("Each cell: mean ± error, then (deviation from the Δt → 0 limit in combined errors).\n")
        print("| Δt | " + " | ".join(KEYS) + " | steps | converged |")
        print("|---" * (len(KEYS) + 3) + "|")
        lim = {}
        for k in KEYS:
            d = [r[0] for r in rs]
            m = [r[1]["observables"][k]["mean"] for r in rs]
            e = [r[1]["observables"][k]["err"] for r in rs]
            lim[k] = limit(d, m, e) if len(rs) >= 3 else (math.nan, math.nan)
        for dt, s in rs:
            cells = []
            ok = all(s["observables"][k]["converged"] for k in KEYS)
            for k in KEYS:
                o = s["observables"][k]
                a, ae = lim[k]
                z = (o["mean"] - a) / math.hypot(o["err"], ae)
                cells.append(f"{o['mean']:.4g} ± {o['err']:.2g} ({z:+.1f})")
            print(f"| {dt:g} | " + " | ".join(cells) + f" | {s['performance']['steps']} | {'yes' if ok else 'no'} |")
        print("| Δt → 0 | " + " | ".join(f"{lim[k][0]:.4g} ± {lim[k][1]:.2g}" for k in KEYS) + " | | |\n")


if __name__ == "__main__":
    main()
