#!/usr/bin/python3
"""Exit 0 when two run directories hold bit-identical results: timeseries.h5, final.gsd and
trajectory.gsd byte for byte, summary.json equal in every number except its performance block.
Usage: compare_runs.py REF_DIR OTHER_DIR"""
import filecmp
import json
import sys

ref, other = sys.argv[1], sys.argv[2]
bad = []
for f in ["timeseries.h5", "final.gsd", "trajectory.gsd"]:
    if not filecmp.cmp(f"{ref}/{f}", f"{other}/{f}", shallow=False):
        bad.append(f)
a = json.load(open(f"{ref}/summary.json"))
b = json.load(open(f"{other}/summary.json"))
a.pop("performance")
b.pop("performance")
if a != b:
    bad.append("summary.json")
if bad:
    print(f"{other} differs from {ref}: {', '.join(bad)}", file=sys.stderr)
    sys.exit(1)
