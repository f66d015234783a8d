#!/usr/bin/python3
"""Synthetic run directories for the analysis tests: summary.json files as `shearjam run`
writes them, with values from known laws and 1% Gaussian noise (seeded).
alpha = 4: critical scaling, Eq. 31 with phi_J = 0.9058, beta = 2.98, y = 0.85,
ln g = -4.3 + 4 x + x^2 (the paper's window and rates).
alpha = 1: Herschel-Bulkley p = 0.5 (phi - 0.88)^1.1 + 2 rate^0.4, sigma = 0.35 p.
Also: a duplicate seed of one point, a run in progress, a truncated and a key-less summary.
Usage: make_synthetic_runs.py DIR"""
import json
import math
import os
import random
import sys

root = sys.argv[1]
rng = random.Random(3)
NB = 113


def noisy(v, rel=0.01):
    return v * (1 + rel * rng.gauss(0, 1)), rel * abs(v)


def summary(alpha, phi, rate, p, seed=1):
    obs = {}

    def put(k, v, rel=0.01):
        m, e = noisy(v, rel)
        obs[k] = {"mean": m, "err": e, "blocks": 16, "converged": True}

    put("p", p)
    put("sigma", 0.35 * p)
    put("eta_p", p / rate)
    put("eta", 0.35 * p / rate)
    put("mu", 0.35)
    put("J", rate / p)
    put("theta_minus_deg", 20 + 25 * (0.92 - phi) * 10)
    put("Z", 3.0 + 30 * (phi - 0.8))
    put("Z_no_rattlers", 3.5 + 25 * (phi - 0.8))
    put("Z_side_once", 3.0 + 20 * (phi - 0.8))
    put("rattler_fraction", 0.05)
    put("frac_side_side", 0.45)
    put("frac_tip_side", 0.4)
    put("frac_tip_tip", 0.15)
    put("P_side", 0.5)
    for m in (2, 4, 6):
        put(f"C{m}", 0.3 / m)
        put(f"theta_c{m}_deg", 90.0)
    put("R_half_pi", 1.3)
    edges = [math.pi * k / NB for k in range(NB + 1)]
    P = [1 + 0.3 * math.cos(2 * (0.5 * (a + b))) for a, b in zip(edges[:-1], edges[1:])]
    return {
        "version": "synthetic",
        "config": {"system": {"N": 1024, "alpha": alpha, "phi": phi, "radius_ratio": 1.4, "seed": seed},
                   "shear": {"rate": rate, "strain": 30.0, "discard": 10.0}},
        "strain": {"total": 30.0, "discard": 10.0, "samples": 2000, "sample_every": 0.01},
        "observables": obs,
        "contact_angle": {"theta_edges": edges, "u_edges": [0.5 * k / NB for k in range(NB + 1)], "P": P,
                          "P_err": [0.02] * NB, "R": [1.0] * NB, "R_err": [0.02] * NB},
        "performance": {"steps": 1, "wall_seconds": 1.0},
    }


def write(path, s):
    os.makedirs(path, exist_ok=True)
    open(os.path.join(path, "config.toml"), "w").write("# synthetic\n")
    if s is not None:
        json.dump(s, open(os.path.join(path, "summary.json"), "w"))


phi_j, beta, y, c = 0.9058, 2.98, 0.85, (-4.3, 4.0, 1.0)
znu = beta + y
for phi in (0.880, 0.885, 0.890, 0.895, 0.900, 0.903, 0.906, 0.908, 0.911):
    for rate in (1e-4, 6e-5, 4e-5, 2e-5, 1e-5):
        x = (phi - phi_j) / rate ** (1 / znu)
        p = rate ** (y / znu) * math.exp(c[0] + c[1] * x + c[2] * x * x)
        write(f"{root}/alpha=4/phi={phi:.4f}/rate={rate:g}/seed=1", summary(4.0, phi, rate, p))
for phi in (0.87, 0.88, 0.885, 0.89, 0.90, 0.91, 0.92, 0.93):
    for rate in (1e-6, 3e-6, 1e-5, 3e-5, 1e-4):
        p = 0.5 * max(phi - 0.88, 0.0) ** 1.1 + 2 * rate ** 0.4
        write(f"{root}/alpha=1/phi={phi:.4f}/rate={rate:g}/seed=1", summary(1.0, phi, rate, p))
        if phi == 0.90 and rate == 1e-5:
            write(f"{root}/alpha=1/phi={phi:.4f}/rate={rate:g}/seed=2", summary(1.0, phi, rate, p, seed=2))
write(f"{root}/bad/running", None)
os.makedirs(f"{root}/bad/truncated", exist_ok=True)
open(f"{root}/bad/truncated/summary.json", "w").write('{"config": {"system": {"alp')
write(f"{root}/bad/nokeys", {"config": {"system": {"alpha": 1.0}}})
print(f"synthetic runs written to {root}")
