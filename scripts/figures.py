#!/usr/bin/python3
"""The paper's figures from an analysis directory: reads OUT/points.csv, OUT/runs.csv (for the
contact-angle arrays in each run's summary.json) and OUT/fits.json; writes OUT/fig_*.png (200
dpi) and OUT/fig_*.pdf for every figure the data allow. Run by `shearjam analyze` (embedded in
the binary); usable alone: /usr/bin/python3 scripts/figures.py OUT"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

out = sys.argv[1]


def read_csv(name):
    path = os.path.join(out, name)
    if not os.path.exists(path):
        return []
    with open(path) as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        for k, v in list(r.items()):
            if k == "path":
                continue
            try:
                r[k] = float(v) if v != "" else math.nan
            except ValueError:
                pass
    return rows


all_points = read_csv("points.csv")
all_runs = read_csv("runs.csv")
fits = json.load(open(os.path.join(out, "fits.json")))
made = []

# Figures never mix system sizes: each alpha is drawn at its main N (the one with the most state
# points); the other sizes appear in the finite-size figure only.
main_n = {}
for a in {r["alpha"] for r in all_points}:
    counts = {}
    for r in all_points:
        if r["alpha"] == a:
            counts[r["N"]] = counts.get(r["N"], 0) + 1
    main_n[a] = max(sorted(counts), key=lambda n: counts[n])


def at_main_n(e):
    return e.get("N", main_n.get(e["alpha"])) == main_n.get(e["alpha"])


points = [r for r in all_points if at_main_n(r)]
runs = [r for r in all_runs if at_main_n(r)]
for k in ("herschel_bulkley", "herschel_bulkley_rejected", "phi_J", "scaling", "collapse", "Z_J"):
    fits[k] = [e for e in fits.get(k, []) if at_main_n(e) and e.get("status", "ok") == "ok"]


def val(r, k):
    return r.get(k, math.nan), r.get(k + "_err", math.nan)


def save(fig, name):
    fig.tight_layout()
    for ext in ("png", "pdf"):
        path = os.path.join(out, f"fig_{name}.{ext}")
        try:
            fig.savefig(path, dpi=200)
        except OSError as e:  # a full disk or quota: one line, not a traceback
            print(f"figures: cannot write {path}: {e.strerror}", file=sys.stderr)
            sys.exit(1)
    plt.close(fig)
    made.append(name)


def tag(a):
    return f"{a:g}".replace(".", "p")


alphas = sorted({r["alpha"] for r in points})
phi_j = {}  # alpha -> phi_J (from p, power law; else quadratic; else the one Z_J used)
for e in fits.get("phi_J", []):
    if e["quantity"] == "p" and (e["method"] == "power" or e["alpha"] not in phi_j):
        phi_j[e["alpha"]] = e["phi_J"]
for e in fits.get("Z_J", []):  # a phi_J given in the analysis config, or from the scaling fit
    phi_j.setdefault(e["alpha"], e["phi_J"])


def by(rows, key):
    d = {}
    for r in rows:
        d.setdefault(r[key], []).append(r)
    return {k: sorted(v, key=lambda r: (r["phi"], r["rate"])) for k, v in sorted(d.items())}


def errplot(ax, rows, x, y, label, xf=lambda r, v: v, **kw):
    rs = [r for r in rows if not math.isnan(r.get(y, math.nan))]
    if not rs:
        return False
    xs = [xf(r, r[x]) for r in rs]
    ax.errorbar(xs, [r[y] for r in rs], yerr=[r.get(y + "_err", 0) or 0 for r in rs], marker="o",
                ms=3, capsize=2, lw=1, label=label, **kw)
    return True


def smallest_rate(rows):
    return min(r["rate"] for r in rows)


# Fig. 4: theta_minus vs phi by alpha, at each alpha's smallest rate
fig, ax = plt.subplots(figsize=(5, 3.6))
n = 0
for a, rows in by(points, "alpha").items():
    rmin = smallest_rate(rows)
    n += errplot(ax, [r for r in rows if r["rate"] == rmin], "phi", "theta_minus_deg", f"α = {a:g} (γ̇ = {rmin:g})")
if n:
    ax.set_xlabel("packing fraction φ")
    ax.set_ylabel("minimal stress axis θ₋ (deg)")
    ax.legend(fontsize=7)
    save(fig, "04_theta_minus")
else:
    plt.close(fig)

for a, rows in by(points, "alpha").items():
    rates = by(rows, "rate")
    # Fig. 4b: theta_minus vs phi at each rate, with N1/sigma_xy = 2/tan(2 theta_minus)
    fig, axs = plt.subplots(1, 2, figsize=(9, 3.6))
    for r, rs in rates.items():
        errplot(axs[0], rs, "phi", "theta_minus_deg", f"γ̇ = {r:g}")
        rs2 = [dict(x, ratio=x["N1"] / x["sigma_xy"],
                    ratio_err=abs(x["N1"] / x["sigma_xy"]) * math.hypot(x["N1_err"] / x["N1"], x["sigma_xy_err"] / x["sigma_xy"]))
               for x in rs if x.get("sigma_xy", 0) and x.get("N1", 0) and not math.isnan(x.get("N1_err", math.nan))]
        errplot(axs[1], rs2, "phi", "ratio", f"γ̇ = {r:g}")
    axs[0].set_ylabel("minimal stress axis θ₋ (deg)")
    axs[1].set_ylabel("N₁ / σ_xy")
    for ax in axs:
        ax.set_xlabel("packing fraction φ")
        if a in phi_j:
            ax.axvline(phi_j[a], ls="--", c="gray", lw=0.8)
    axs[0].legend(fontsize=7)
    fig.suptitle(f"α = {a:g}")
    save(fig, f"04b_theta_minus_alpha{tag(a)}")
    # Fig. 5: eta_p and p vs phi by rate
    fig, axs = plt.subplots(1, 2, figsize=(9, 3.6))
    for r, rs in rates.items():
        errplot(axs[0], rs, "phi", "eta_p", f"γ̇ = {r:g}")
        errplot(axs[1], rs, "phi", "p", f"γ̇ = {r:g}")
    for ax, lab in zip(axs, ["pressure viscosity η_p = p/γ̇", "pressure p (k_e/(2R_s)²)"]):
        ax.set_yscale("log")
        ax.set_xlabel("packing fraction φ")
        ax.set_ylabel(lab)
        if a in phi_j:
            ax.axvline(phi_j[a], ls="--", c="gray", lw=0.8)
    axs[0].legend(fontsize=7)
    fig.suptitle(f"α = {a:g}")
    save(fig, f"05_p_eta_p_alpha{tag(a)}")
    # Fig. 11: mu vs phi by rate
    fig, ax = plt.subplots(figsize=(5, 3.6))
    for r, rs in rates.items():
        errplot(ax, rs, "phi", "mu", f"γ̇ = {r:g}")
    ax.set_xlabel("packing fraction φ")
    ax.set_ylabel("macroscopic friction μ = σ/p")
    ax.legend(fontsize=7)
    ax.set_title(f"α = {a:g}")
    save(fig, f"11_mu_alpha{tag(a)}")
    # Fig. 7: p vs rate at each phi with the Herschel-Bulkley curves
    hb = [e for e in fits.get("herschel_bulkley", []) if e["alpha"] == a and e["quantity"] == "p"]
    if len(rates) >= 2:
        fig, ax = plt.subplots(figsize=(5, 3.8))
        for phi, rs in by(rows, "phi").items():
            rs = sorted(rs, key=lambda r: r["rate"])
            line = ax.errorbar([r["rate"] for r in rs], [r["p"] for r in rs], yerr=[r["p_err"] for r in rs],
                               marker="o", ms=3, ls="none", capsize=2, label=f"φ = {phi:g}")
            for e in hb:
                if abs(e["phi"] - phi) < 1e-12:
                    g = np.geomspace(min(r["rate"] for r in rs), max(r["rate"] for r in rs), 50)
                    ax.plot(g, e["y0"] + e["c"] * g ** e["n"], c=line[0].get_color(), lw=1)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("strain rate γ̇ (1/t₀)")
        ax.set_ylabel("pressure p")
        ax.set_title(f"α = {a:g}: Herschel–Bulkley p = p₀ + c γ̇ⁿ")
        ax.legend(fontsize=6, ncol=2)
        save(fig, f"07_hb_alpha{tag(a)}")
    # Fig. 16: Z vs phi by rate (rattlers included / excluded)
    if any(not math.isnan(r.get("Z_no_rattlers", math.nan)) for r in rows):
        fig, ax = plt.subplots(figsize=(5, 3.6))
        for r, rs in rates.items():
            errplot(ax, rs, "phi", "Z", f"γ̇ = {r:g}, with rattlers", mfc="none")
            errplot(ax, rs, "phi", "Z_no_rattlers", f"γ̇ = {r:g}, without")
        ax.set_xlabel("packing fraction φ")
        ax.set_ylabel("contact number Z")
        ax.legend(fontsize=6)
        ax.set_title(f"α = {a:g}")
        save(fig, f"16_Z_alpha{tag(a)}")
    # Fig. 23: C_m and theta_m vs phi by rate
    if any(not math.isnan(r.get("C2", math.nan)) for r in rows):
        fig, axs = plt.subplots(2, 3, figsize=(11, 6))
        for k, m in enumerate((2, 4, 6)):
            for r, rs in rates.items():
                errplot(axs[0][k], rs, "phi", f"C{m}", f"γ̇ = {r:g}")
                errplot(axs[1][k], rs, "phi", f"theta_c{m}_deg", f"γ̇ = {r:g}")
            axs[0][k].set_ylabel(f"C{m}")
            axs[1][k].set_ylabel(f"ϑ{m} (deg)")
            axs[1][k].axhline(90, ls="--", c="gray", lw=0.8)
            for ax in (axs[0][k], axs[1][k]):
                ax.set_xlabel("packing fraction φ")
        axs[0][0].legend(fontsize=6)
        fig.suptitle(f"α = {a:g}")
        save(fig, f"23_Cm_alpha{tag(a)}")

# Fig. 6: scaling parameters vs rate_max, and the collapse
for a in sorted({e["alpha"] for e in fits.get("scaling", [])}):
    ok = [e for e in fits["scaling"] if e["alpha"] == a and e.get("status") == "ok"]
    if not ok:
        continue
    fig, axs = plt.subplots(1, 5, figsize=(16, 3.4))
    rm = [e["rate_max"] for e in ok]
    for ax, k, lab in zip(axs, ["phi_J", "beta", "y", "chi2_dof"], ["φ_J", "β", "y", "χ²/dof"]):
        ax.errorbar(rm, [e[k] for e in ok], yerr=[e.get(k + "_err", 0) for e in ok], marker="o", capsize=2)
        ax.set_xscale("log")
        ax.set_xlabel("γ̇_max")
        ax.set_ylabel(lab)
    for c in fits.get("collapse", []):
        if c["alpha"] != a:
            continue
        byr = {}
        for p in c["points"]:
            byr.setdefault(p["rate"], []).append(p)
        for r, ps in sorted(byr.items()):
            ps = sorted(ps, key=lambda p: p["x"])
            axs[4].errorbar([p["x"] for p in ps], [p["p_scaled"] for p in ps], yerr=[p["p_scaled_err"] for p in ps],
                            marker="o", ms=3, capsize=2, label=f"γ̇ = {r:g}")
        axs[4].set_yscale("log")
        axs[4].set_xlabel(r"$x = (\phi - \phi_J)/\dot\gamma^{1/z\nu}$")
        axs[4].set_ylabel(r"$p/\dot\gamma^{q}$")
        axs[4].set_title(f"collapse, γ̇_max = {c['rate_max']:g}", fontsize=8)
        axs[4].legend(fontsize=6)
    fig.suptitle(f"α = {a:g}: critical scaling fit (Eq. 31)")
    save(fig, f"06_scaling_alpha{tag(a)}")

# Fig. 8 and 10: yield stress and HB exponent vs phi by alpha
for q, name, y0lab, nlab in [("p", "08_p0_n", "p₀", "n"), ("sigma", "10_sigma0_n", "σ₀", "n′")]:
    hb = [e for e in fits.get("herschel_bulkley", []) if e["quantity"] == q]
    if not hb:
        continue
    fig, axs = plt.subplots(1, 2, figsize=(9, 3.6))
    for a in sorted({e["alpha"] for e in hb}):
        es = sorted([e for e in hb if e["alpha"] == a], key=lambda e: e["phi"])
        axs[0].errorbar([e["phi"] for e in es], [e["y0"] for e in es], yerr=[e["y0_err"] for e in es], marker="o",
                        ms=3, capsize=2, label=f"α = {a:g}")
        axs[1].errorbar([e["phi"] for e in es], [e["n"] for e in es], yerr=[e["n_err"] for e in es], marker="o",
                        ms=3, capsize=2)
    axs[0].set_ylabel(f"yield stress {y0lab}")
    axs[1].set_ylabel(f"Herschel–Bulkley exponent {nlab}")
    for ax in axs:
        ax.set_xlabel("packing fraction φ")
    axs[0].legend(fontsize=7)
    save(fig, name)

# compression-driven jamming (shearjam jam; the paper's Ref. 25 points): mean over seeds per
# (protocol, N), drawn as crosses in Figs. 9, 17, 18
comp = [e for e in fits.get("compression", []) if e.get("phi_J")]


def comp_plot(ax, key, label=None, **kw):
    for (proto, n) in sorted({(e["protocol"], e["N"]) for e in comp}):
        es = sorted([e for e in comp if (e["protocol"], e["N"]) == (proto, n) and e.get(key)], key=lambda e: e["alpha"])
        if es:
            ax.errorbar([e["alpha"] for e in es], [e[key]["mean"] for e in es],
                        yerr=[e[key]["err"] or 0.0 for e in es], marker="x", ls=":", capsize=2,
                        label=label if label else f"compression ({proto}, N = {n})", **kw)
            label = "_nolegend_" if label else None


# Fig. 9: phi_J vs alpha
pj = fits.get("phi_J", [])
if pj or comp:
    fig, ax = plt.subplots(figsize=(5, 3.6))
    for q in ("p", "sigma"):
        for m in ("power", "quadratic"):
            es = sorted([e for e in pj if e["quantity"] == q and e["method"] == m], key=lambda e: e["alpha"])
            if es:
                ax.errorbar([e["alpha"] for e in es], [e["phi_J"] for e in es], yerr=[e["phi_J_err"] for e in es],
                            marker="o", ms=4, capsize=2, label=f"from {q}₀, {m}")
    sc = [e for e in fits.get("scaling", []) if e.get("status") == "ok"]
    if sc:
        ax.errorbar([e["alpha"] for e in sc], [e["phi_J"] for e in sc], yerr=[e["phi_J_err"] for e in sc], marker="s",
                    ls="none", label="critical scaling")
    comp_plot(ax, "phi_J", color="k")
    alphas = {e["alpha"] for e in pj} | {e["alpha"] for e in comp}
    if len(alphas) > 1 and min(alphas) > 0:
        ax.set_xscale("log")
    ax.set_xlabel("asphericity α")
    ax.set_ylabel("jamming packing φ_J")
    ax.legend(fontsize=7)
    save(fig, "09_phi_J")

# Figs. 12-14: eta_p, eta, mu vs phi and vs phi/phi_J at each alpha's smallest rate; Fig. 15
if points:
    fig, axs = plt.subplots(2, 3, figsize=(12, 6.5))
    for a, rows in by(points, "alpha").items():
        rmin = smallest_rate(rows)
        rs = [r for r in rows if r["rate"] == rmin]
        for k, (key, lab) in enumerate([("eta_p", "η_p"), ("eta", "η"), ("mu", "μ")]):
            errplot(axs[0][k], rs, "phi", key, f"α = {a:g}")
            if a in phi_j:
                errplot(axs[1][k], rs, "phi", key, f"α = {a:g}", xf=lambda r, v: v / phi_j[a])
            axs[0][k].set_ylabel(lab)
            axs[1][k].set_ylabel(lab)
            if key != "mu":
                axs[0][k].set_yscale("log")
                axs[1][k].set_yscale("log")
    for k in range(3):
        axs[0][k].set_xlabel("packing fraction φ")
        axs[1][k].set_xlabel("φ / φ_J")
    axs[0][0].legend(fontsize=6)
    fig.suptitle("at each α's smallest strain rate")
    save(fig, "12_14_viscosity_friction")
    fig, ax = plt.subplots(figsize=(5, 3.6))
    for a, rows in by(points, "alpha").items():
        errplot(ax, sorted(rows, key=lambda r: r["J"]), "J", "mu", f"α = {a:g}", ls="none")
    ax.set_xscale("log")
    ax.set_xlabel("viscous number J = γ̇/p")
    ax.set_ylabel("macroscopic friction μ")
    ax.legend(fontsize=7)
    save(fig, "15_mu_J")

# Fig. 17, 18: Z_J and contact-type fractions at phi_J vs alpha
# (filled: each alpha's smallest rate; open: the next-smallest, the paper's open symbols)
zj = sorted(fits.get("Z_J", []), key=lambda e: e["alpha"])
rank_style = {0: dict(marker="o"), 1: dict(marker="o", mfc="none", ls="--")}
if zj or comp:
    fig, ax = plt.subplots(figsize=(5, 3.6))
    comp_plot(ax, "Z_J", color="k")
    for rank, kw in rank_style.items():
        es = [e for e in zj if e.get("rate_rank", 0) == rank]
        if es:
            ax.errorbar([e["alpha"] for e in es], [e["Z_J"] for e in es], yerr=[e["Z_J_err"] for e in es], capsize=2,
                        label="smallest γ̇" if rank == 0 else "next-smallest γ̇", **kw)
    ax.set_xlabel("asphericity α")
    ax.set_ylabel("Z_J (rattlers excluded, side–side twice)")
    ax.legend(fontsize=7)
    save(fig, "17_Z_J")
    fig, ax = plt.subplots(figsize=(5, 3.6))
    for (k, lab), colour in zip([("frac_side_side", "side–side"), ("frac_tip_side", "tip–side"),
                                 ("frac_tip_tip", "tip–tip")], ["C0", "C1", "C2"]):
        for rank, kw in rank_style.items():
            es = [e for e in zj if k in e and e[k] is not None and e.get("rate_rank", 0) == rank]
            if es:
                ax.errorbar([e["alpha"] for e in es], [e[k] for e in es], yerr=[e[k + "_err"] for e in es], capsize=2,
                            color=colour, label=lab if rank == 0 else None, **kw)
        comp_plot(ax, k, color=colour, label=f"{lab}, compression")
    ax.set_xlabel("asphericity α")
    ax.set_ylabel("fraction of contacts at φ_J")
    ax.set_title("filled: smallest γ̇, open: next-smallest, ×: compression", fontsize=8)
    ax.legend(fontsize=7)
    save(fig, "18_contact_types")

# Finite size: every (alpha, phi, rate) run at more than one N, observables against N
sizes = {}
for r in all_points:
    sizes.setdefault((r["alpha"], r["phi"], r["rate"]), []).append(r)
common = {k: sorted(v, key=lambda r: r["N"]) for k, v in sizes.items() if len(v) > 1}
if common:
    keys = [("p", "p"), ("sigma", "σ"), ("mu", "μ"), ("theta_minus_deg", "θ₋ (deg)"), ("S2", "S₂"),
            ("Z_no_rattlers", "Z (no rattlers)")]
    fig, axs = plt.subplots(1, len(keys), figsize=(3 * len(keys), 3.2))
    for (a, phi, rate), rs in sorted(common.items()):
        for ax, (k, lab) in zip(axs, keys):
            errplot(ax, rs, "N", k, f"α = {a:g}, φ = {phi:g}, γ̇ = {rate:g}")
            ax.set_xscale("log", base=2)
            ax.set_xlabel("N")
            ax.set_ylabel(lab)
    axs[0].legend(fontsize=6)
    fig.suptitle("finite-size check: the same state point at several N")
    save(fig, "finite_size")

# Figs. 20-22, 25: P(theta) and R(theta) from the runs' summary.json
arrays = []
for r in runs:
    try:
        s = json.load(open(os.path.join(r["path"], "summary.json")))
    except (OSError, ValueError):
        continue
    ca = s.get("contact_angle")
    if ca and ca.get("P"):
        arrays.append((r, ca))
# Several runs (seeds) of one state point: their arrays averaged with equal weights.
merged = {}
for r, ca in arrays:
    merged.setdefault((r["alpha"], r["phi"], r["rate"]), []).append((r, ca))
arrays = []
for group in merged.values():
    r, ca = group[0]
    if len(group) > 1:
        ca = dict(ca)
        for k in ("P", "R"):
            ca[k] = list(np.nanmean([[math.nan if v is None else v for v in c[k]] for _, c in group], axis=0))
    arrays.append((r, ca))


def centres(ca):
    e = np.array(ca["theta_edges"], float)
    return 0.5 * (e[1:] + e[:-1])


def arr(ca, k):
    return np.array([math.nan if v is None else v for v in ca[k]], float)


if arrays:
    for a in sorted({r["alpha"] for r, _ in arrays}):
        sel = [(r, ca) for r, ca in arrays if r["alpha"] == a]
        target = phi_j.get(a, max(r["phi"] for r, _ in sel))
        phis = sorted({r["phi"] for r, _ in sel})
        near = min(phis, key=lambda p: abs(p - target))
        fig, axs = plt.subplots(1, 2, figsize=(10, 3.8))
        for r, ca in sorted([x for x in sel if x[0]["phi"] == near], key=lambda x: x[0]["rate"]):  # Fig. 20
            axs[0].plot(centres(ca), arr(ca, "P"), lw=1, label=f"γ̇ = {r['rate']:g}")
        rmin = min(r["rate"] for r, _ in sel)
        for r, ca in sorted([x for x in sel if x[0]["rate"] == rmin], key=lambda x: x[0]["phi"]):  # Fig. 21
            axs[1].plot(centres(ca), arr(ca, "P"), lw=1, label=f"φ = {r['phi']:g}")
        for ax in axs:
            ax.axhline(1, ls="--", c="gray", lw=0.8)
            ax.set_xlabel("polar angle ϑ from the spine (rad)")
            ax.set_ylabel("P(ϑ) per unit length")
            ax.set_yscale("log")
            ax.legend(fontsize=6)
        axs[0].set_title(f"α = {a:g}, φ = {near:g}", fontsize=9)
        axs[1].set_title(f"α = {a:g}, γ̇ = {rmin:g}", fontsize=9)
        save(fig, f"20_21_P_theta_alpha{tag(a)}")
    fig, axs = plt.subplots(2, 2, figsize=(10, 7))
    for a in sorted({r["alpha"] for r, _ in arrays}):  # Figs. 22, 25 by alpha near phi_J
        sel = [(r, ca) for r, ca in arrays if r["alpha"] == a]
        rmin = min(r["rate"] for r, _ in sel)
        low = [(r, ca) for r, ca in sel if r["rate"] == rmin]
        target = phi_j.get(a, max(r["phi"] for r, _ in low))
        r0, ca0 = min(low, key=lambda x: abs(x[0]["phi"] - target))
        axs[0][0].plot(centres(ca0), arr(ca0, "P"), lw=1, label=f"α = {a:g}")
        axs[1][0].plot(centres(ca0), arr(ca0, "R"), lw=1, label=f"α = {a:g}")
        pts = sorted([p for p in points if p["alpha"] == a and p["rate"] == rmin], key=lambda p: p["phi"])
        scale = phi_j.get(a, 1.0)
        errplot(axs[0][1], pts, "phi", "P_side", f"α = {a:g}", xf=lambda r, v: v / scale)
        errplot(axs[1][1], pts, "phi", "R_half_pi", f"α = {a:g}", xf=lambda r, v: v / scale)
    axs[0][0].set_yscale("log")
    axs[0][0].set_ylabel("P(ϑ)")
    axs[1][0].set_ylabel("force ratio R(ϑ)")
    axs[0][1].set_ylabel("P_side")
    axs[1][1].set_ylabel("R(π/2)")
    for ax in (axs[0][0], axs[1][0]):
        ax.set_xlabel("ϑ (rad)")
        ax.axhline(1, ls="--", c="gray", lw=0.8)
    for ax in (axs[0][1], axs[1][1]):
        ax.set_xlabel("φ / φ_J" if phi_j else "φ")
    axs[0][0].legend(fontsize=6)
    save(fig, "22_25_P_R_by_alpha")
    # Fig. 24: C2 and theta2 vs phi/phi_J by alpha at the smallest rate
    fig, axs = plt.subplots(1, 2, figsize=(9, 3.6))
    for a, rows in by(points, "alpha").items():
        rmin = smallest_rate(rows)
        rs = [r for r in rows if r["rate"] == rmin]
        scale = phi_j.get(a, 1.0)
        errplot(axs[0], rs, "phi", "C2", f"α = {a:g}", xf=lambda r, v: v / scale)
        errplot(axs[1], rs, "phi", "theta_c2_deg", f"α = {a:g}", xf=lambda r, v: v / scale)
    axs[0].set_ylabel("C₂")
    axs[1].set_ylabel("ϑ₂ (deg)")
    for ax in axs:
        ax.set_xlabel("φ / φ_J" if phi_j else "φ")
    axs[0].legend(fontsize=6)
    save(fig, "24_C2_by_alpha")

print(f"figures: {len(made)} written to {out}: " + ", ".join(made))
