#!/usr/bin/python3
"""Reads a shearjam trajectory and final configuration back with Debian's python3-gsd and
checks every field against the HOOMD schema and against the run's own double-precision log.
Usage: check_gsd.py RUN_DIR N ALPHA RADIUS_RATIO RATE DT TRAJECTORY_EVERY STRAIN"""
import json
import math
import sys

import gsd.hoomd
import numpy as np

run, N, alpha, ratio, rate, dt, every, strain = sys.argv[1:9]
N, alpha, ratio, rate, dt, every, strain = int(N), float(alpha), float(ratio), float(rate), float(dt), float(every), float(strain)


def offset(g):  # Lees-Edwards offset in (-1/2, 1/2]
    o = g - math.floor(g + 0.5)
    return o + 1.0 if o <= -0.5 else o


def check_frame(f, k):
    log = f.log
    L = float(log["shearjam/L"][0])
    g = float(log["shearjam/lees_edwards_offset"][0])
    s = float(log["shearjam/strain"][0])
    assert f.configuration.dimensions == 2
    box = f.configuration.box
    assert np.allclose(box, [L, L, 0, g, 0, 0], rtol=1e-6, atol=1e-6), (box, L, g)
    assert abs(g - offset(s)) < 1e-9, (g, s)
    assert f.particles.N == N
    assert list(f.particles.types) == (["small", "big"] if ratio != 1 else ["small"])
    tid = f.particles.typeid
    assert tid.shape == (N,)
    if ratio != 1:
        assert (tid[: N // 2] == 0).all() and (tid[N // 2:] == 1).all()
    for t, shape in enumerate(f.particles.type_shapes):
        R = 0.5 * (ratio if t == 1 else 1.0)
        if alpha > 0:
            assert shape["type"] == "Polygon", shape
            assert abs(shape["rounding_radius"] - R) < 1e-12
            assert np.allclose(shape["vertices"], [[-alpha * R, 0], [alpha * R, 0]], atol=1e-12)
        else:
            assert shape == {"type": "Sphere", "diameter": 2 * R}, shape
    x, y, th = (np.asarray(log[f"particles/shearjam/{c}"]) for c in ("x", "y", "theta"))
    assert x.shape == (N,) and ((x >= 0) & (x < L) & (y >= 0) & (y < L)).all()
    pos = f.particles.position.astype(np.float64)
    assert pos.shape == (N, 3) and (pos[:, 2] == 0).all()
    # inside the centred tilted cell (schema-hoomd.rst), to float precision
    tol = 1e-5 * L
    assert (np.abs(pos[:, 1]) <= L / 2 + tol).all()
    assert (np.abs(pos[:, 0] - g * pos[:, 1]) <= L / 2 + tol).all()
    # the same point as the exact log, up to a lattice vector (L, 0) or (g L, L)
    dy = pos[:, 1] - (y - L / 2)
    dx = pos[:, 0] - (x - L / 2)
    ny = np.round(dy / L)
    dx -= ny * g * L
    assert (np.abs(dy - ny * L) < tol).all() and (np.abs(dx - np.round(dx / L) * L) < tol).all()
    q = f.particles.orientation.astype(np.float64)
    assert np.allclose(np.linalg.norm(q, axis=1), 1, atol=1e-6)
    assert (q[:, 1] == 0).all() and (q[:, 2] == 0).all()
    assert np.allclose(q[:, 0], np.cos(th / 2), atol=1e-6) and np.allclose(q[:, 3], np.sin(th / 2), atol=1e-6)
    return s


traj = gsd.hoomd.open(f"{run}/trajectory.gsd", "rb")
frames = int(round(strain / every)) + 1
assert len(traj) == frames, (len(traj), frames)
steps_per_frame = round(every / (rate * dt))
for k, f in enumerate(traj):
    assert f.configuration.step == k * steps_per_frame, (k, f.configuration.step)
    s = check_frame(f, k)
    assert abs(s - k * steps_per_frame * rate * dt) < 1e-12
final = gsd.hoomd.open(f"{run}/final.gsd", "rb")
assert len(final) == 1
last = traj[len(traj) - 1]
for c in ("x", "y", "theta"):
    assert (final[0].log[f"particles/shearjam/{c}"] == last.log[f"particles/shearjam/{c}"]).all()
check_frame(final[0], 0)
summary = json.load(open(f"{run}/summary.json"))
assert abs(summary["strain"]["total"] - float(final[0].log["shearjam/strain"][0])) < 1e-12
print(f"gsd: {len(traj)} frames of {run} read back and checked")
