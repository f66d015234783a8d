#!/usr/bin/python3
"""The side-by-side table of a study: the paper's values next to ours, from an analysis
directory (fits.json, points.csv) and a list of comparisons (paper.json in the study).

paper.json: a list of entries
  {"quantity": "φ_J from p₀ (Fig. 9)", "paper": 0.906, "paper_err": 0.001,
   "table": "phi_J", "match": {"alpha": 4, "N": 256, "quantity": "p", "method": "power"},
   "key": "phi_J", "comment": "..."}
"table" is a list in fits.json (phi_J, herschel_bulkley, scaling, Z_J) or "points" (points.csv);
"match" selects one entry (numbers compared to 1e-9 relative); "key" the value, its error
"key_err". Missing or failed entries print as "not available" with the reason when known.

Usage: /usr/bin/python3 scripts/paper_table.py ANALYSIS_DIR paper.json > paper-table.md"""
import csv
import json
import math
import os
import sys


def same(a, b):
    if isinstance(b, (int, float)) and isinstance(a, (int, float)):
        return math.isclose(float(a), float(b), rel_tol=1e-9, abs_tol=1e-12)
    return a == b


def load_points(an):
    rows = []
    with open(os.path.join(an, "points.csv")) as f:
        for r in csv.DictReader(f):
            rows.append({k: (float(v) if v not in ("",) and k != "path" else math.nan) if k != "path" else v
                         for k, v in r.items()})
    return rows


def fmt(v, e):
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "—"
    if e is None or not (e > 0) or math.isnan(e):
        return f"{v:.4g}"
    digits = max(0, 1 - int(math.floor(math.log10(e))))
    if digits > 8 or abs(v) < 1e-3:
        return f"{v:.3e} ± {e:.1e}"
    return f"{v:.{digits}f} ± {e:.{digits}f}"


def main():
    an, spec = sys.argv[1], sys.argv[2]
    fits = json.load(open(os.path.join(an, "fits.json")))
    points = load_points(an)
    entries = json.load(open(spec))
    print("| quantity | paper | shearjam | difference (σ) | comment |")
    print("|---|---|---|---|---|")
    for e in entries:
        rows = points if e["table"] == "points" else fits.get(e["table"], [])
        hit = [r for r in rows if all(k in r and same(r[k], v) for k, v in e["match"].items())]
        ours, err, note = None, None, ""
        if not hit:
            note = "not available: no such entry in this analysis"
        else:
            r = hit[0]
            if r.get("status", "ok") != "ok":
                note = f"not available: {r.get('reason', 'fit failed')}"
            else:
                ours, err = r.get(e["key"]), r.get(e["key"] + "_err")
        paper = fmt(e["paper"], e.get("paper_err")) if e["paper"] is not None else "(qualitative)"
        diff = "—"
        if e["paper"] is not None and ours is not None and not (isinstance(ours, float) and math.isnan(ours)):
            total = math.hypot(err or 0.0, e.get("paper_err") or 0.0)
            diff = f"{(ours - e['paper']) / total:+.1f}" if total > 0 else "—"
        comment = "; ".join(x for x in (note, e.get("comment", "")) if x)
        print(f"| {e['quantity']} | {paper} | {fmt(ours, err) if ours is not None else '—'} | {diff} | {comment} |")


if __name__ == "__main__":
    main()
