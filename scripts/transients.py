#!/usr/bin/python3
"""Transients of runs from their time series: p and S2 (or other quantities) against strain in
windows of fixed strain, the discard of each run marked, and a table of how far the first
window after the discard lies from the mean of the later windows, in units of their scatter
(standard deviation of one window mean): |value| > 2 says the transient outlasts the discard.

Usage: /usr/bin/python3 scripts/transients.py OUT.png [--window 2] [--keys p,S2] RUN_DIR...
Prints one line per run; writes OUT.png with one panel per quantity."""
import argparse
import json
import os

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def windows(strain, y, width):
    """Means of y over consecutive strain windows of the given width."""
    edges = np.arange(0.0, strain[-1] + 1e-9, width)
    centres, means = [], []
    for a, b in zip(edges[:-1], edges[1:]):
        m = (strain > a) & (strain <= b)
        if m.sum() > 0:
            centres.append(0.5 * (a + b))
            means.append(float(np.mean(y[m])))
    return np.array(centres), np.array(means)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--window", type=float, default=2.0, help="strain per window")
    ap.add_argument("--keys", default="p,S2")
    a = ap.parse_args()
    keys = a.keys.split(",")
    fig, axs = plt.subplots(1, len(keys), figsize=(5.2 * len(keys), 3.8))
    axs = np.atleast_1d(axs)
    print(f"{'run':50s} " + " ".join(f"{k + ' first/rest (sigma)':>24s}" for k in keys))
    colours = plt.cm.viridis(np.linspace(0.0, 0.92, len(a.runs)))
    for run, colour in zip(a.runs, colours):
        cfg = json.load(open(os.path.join(run, "summary.json")))["config"]
        discard = cfg["shear"]["discard"]
        label = f"φ = {cfg['system']['phi']:g}, γ̇ = {cfg['shear']['rate']:g}"
        with h5py.File(os.path.join(run, "timeseries.h5"), "r") as f:
            strain = np.asarray(f["strain"])
            cols = []
            for ax, k in zip(axs, keys):
                c, m = windows(strain, np.asarray(f[k]), a.window)
                ax.plot(c, m, marker="o", ms=2, lw=1, label=label, color=colour)
                ax.axvline(discard, color=colour, ls=":", lw=0.8)
                after = m[c > discard + 0.5 * a.window]
                if len(after) >= 3:
                    rest = after[1:]
                    cols.append(f"{(after[0] - rest.mean()) / (np.std(rest, ddof=1) or 1):+24.2f}")
                else:
                    cols.append(f"{'n/a':>24s}")
        print(f"{run:50s} " + " ".join(cols))
    for ax, k in zip(axs, keys):
        ax.set_xlabel("strain γ")
        ax.set_ylabel(f"{k} (mean over Δγ = {a.window:g})")
        if k in ("p", "sigma", "energy"):
            ax.set_yscale("log")
    axs[0].legend(fontsize=6)
    fig.suptitle("transients; dotted: each run's discard", fontsize=9)
    fig.tight_layout()
    fig.savefig(a.out, dpi=150)


if __name__ == "__main__":
    main()
