#!/usr/bin/python3
"""Helpers of test_studies.sh.
pick STUDY: prints the run directory of the cheapest finished point (fewest particle-steps,
  or for compressions particle-FIRE-iterations) that starts from a random configuration
  (init.from empty), so it needs no other point, and the command that re-runs it (run, jam).
compare COMMITTED RERUN VERSION: exits 1 unless every observable and contact-angle array of the
  re-run equals the committed one exactly (same major.minor version: the minor version changes
  whenever the engine's numbers change, patch releases keep them) or, for another version,
  every observable mean lies within 4 combined errors (a changed trajectory is an
  independent-ish sample of the same state point)."""
import glob
import json
import math
import os
import sys


def pick(study):
    best = None
    for f in glob.glob(os.path.join(study, "runs*", "**", "summary.json"), recursive=True):
        s = json.load(open(f))
        if s["config"]["init"]["from"]:
            continue
        jam = "jamming" in s
        work = s["jamming"]["iterations"] if jam else s["performance"]["steps"]
        cost = work * s["config"]["system"]["N"]
        if best is None or cost < best[0]:
            best = (cost, os.path.dirname(f), "jam" if jam else "run")
    if best is None:
        sys.exit(1)
    print(best[1], best[2])


def compare(committed, rerun, version):
    a, b = json.load(open(committed)), json.load(open(rerun))
    minor = lambda v: v.split(".")[:2]
    same = minor(a["version"]) == minor(version.split()[-1])
    if "jamming" in a:  # a compression: the whole block, or phi_J within 0.02 across versions
        x, y = a["jamming"], b.get("jamming", {})
        bad = [k for k in x if x[k] != y.get(k)] if same else \
            ([] if abs(x["phi_J"] - y.get("phi_J", 1e9)) < 0.02 else ["phi_J"])
        print(f"{rerun}: jamming block {'bit for bit' if same else 'phi_J within 0.02'}: "
              f"{'ok' if not bad else ', '.join(bad) + ' differ'}")
        sys.exit(1 if bad else 0)
    bad = []
    for k, x in a["observables"].items():
        y = b["observables"].get(k)
        if y is None:
            bad.append(f"{k}: missing in the re-run")
        elif same and x != y:
            bad.append(f"{k}: {x} != {y}")
        elif not same and x["mean"] is not None:
            e = math.hypot(x["err"] or 0, y["err"] or 0)
            if abs(x["mean"] - y["mean"]) > 4 * e:
                bad.append(f"{k}: {x['mean']} vs {y['mean']} (> 4 x {e:.3g})")
    if same:
        for k in ("P", "R", "P_small", "P_big"):
            if a.get("contact_angle", {}).get(k) != b.get("contact_angle", {}).get(k):
                bad.append(f"contact_angle.{k} differs")
        if a["strain"] != b["strain"]:
            bad.append(f"strain: {a['strain']} != {b['strain']}")
    for line in bad:
        print(line, file=sys.stderr)
    print(f"{rerun}: {len(a['observables'])} observables, "
          f"{'bit for bit (versions ' + a['version'] + ', ' + version.split()[-1] + ')' if same else 'within 4 errors (versions differ)'}: "
          f"{'ok' if not bad else str(len(bad)) + ' differ'}")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    if sys.argv[1] == "pick":
        pick(sys.argv[2])
    else:
        compare(*sys.argv[2:5])
