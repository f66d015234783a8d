#!/usr/bin/python3
"""How much of the scatter of p at fixed rate follows each run's nematic order S2.

Reads `shearjam analyze`'s runs.csv (one row per run). At each rate (and N) it fits
ln p = a + b phi over the runs (every seed its own point), then ln p = a + b phi + c S2, and
prints a markdown table: runs, packings, the correlation r of the first fit's residuals with S2,
the rms residual of both fits (as a fraction of p), and c = d ln p / d S2 at fixed phi.

Usage: scripts/s2_residuals.py ANALYSIS_DIR [--alpha A] [--phi-min X] [--phi-max Y]
Debian's /usr/bin/python3 with python3-numpy.
"""
import argparse
import csv
import os
import sys

import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("analysis")
    ap.add_argument("--alpha", type=float, default=4.0)
    ap.add_argument("--phi-min", type=float, default=0.0)
    ap.add_argument("--phi-max", type=float, default=1.0)
    a = ap.parse_args()
    rows = list(csv.DictReader(open(os.path.join(a.analysis, "runs.csv"))))
    groups = {}
    for r in rows:
        if float(r["alpha"]) != a.alpha:
            continue
        phi = float(r["phi"])
        if not (a.phi_min <= phi <= a.phi_max) or not r["p"] or not r["S2"]:
            continue
        groups.setdefault((int(r["N"]), float(r["rate"])), []).append(
            (phi, float(r["p"]), float(r["S2"])))
    print("| N | rate | runs | packings | r(residual of ln p vs phi, S2) | rms residual, phi only | "
          "rms residual, phi and S2 | d ln p / d S2 |")
    print("|---|---|---|---|---|---|---|---|")
    for (n, rate), g in sorted(groups.items(), key=lambda kv: (kv[0][0], -kv[0][1])):
        phi, p, s2 = (np.array(c) for c in zip(*g))
        if len(phi) < 5 or len(set(phi)) < 3:
            continue
        y = np.log(p)
        A1 = np.column_stack([np.ones_like(phi), phi])
        res1 = y - A1 @ np.linalg.lstsq(A1, y, rcond=None)[0]
        A2 = np.column_stack([np.ones_like(phi), phi, s2])
        c2 = np.linalg.lstsq(A2, y, rcond=None)[0]
        res2 = y - A2 @ c2
        r = np.corrcoef(res1, s2)[0, 1]
        rms = lambda v: float(np.sqrt(np.mean(v ** 2)))
        print(f"| {n} | {rate:g} | {len(phi)} | {len(set(phi))} | {r:+.2f} | {100 * rms(res1):.1f}% "
              f"| {100 * rms(res2):.1f}% | {c2[2]:+.1f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
