#!/usr/bin/env bash
# Golden summaries: two fixed short runs (tests/golden/*.toml) must reproduce the committed
# summary.json (minus performance) exactly — every observable, error, contact-angle array. A
# change of the engine's numbers shows here first; update the files only deliberately
# (tests/golden/README.md says how and why the bits last changed).
source "$(dirname "${BASH_SOURCE[0]}")/common.sh" "$1"
golden="$2"
# Each run also on 3 threads: the threaded kernels must give the same bits.
for c in rods disks; do
for t in 1 3; do
  "$SHEARJAM" run "$golden/$c.toml" --out "$c-$t" --threads $t --quiet > /dev/null || fail "$c run ($t threads)"
  $py - "$golden/$c.summary.json" "$c-$t/summary.json" $t <<'PY' || fail "$c on $t threads: summary differs from the golden file"
import json, sys
a = json.load(open(sys.argv[1]))
b = json.load(open(sys.argv[2]))
assert b.pop("performance")["threads"] == int(sys.argv[3]), "performance.threads"
minor = lambda v: v.split(".")[:2]
assert minor(a.pop("version")) == minor(b.pop("version")), "engine version changed: update the golden files"
bad = [k for k in sorted(set(a) | set(b)) if a.get(k) != b.get(k)]
for k in bad:
    if isinstance(a.get(k), dict):
        sub = [s for s in sorted(set(a[k]) | set(b.get(k, {}))) if a[k].get(s) != b.get(k, {}).get(s)]
        print(f"{k}: {sub[:8]} differ", file=sys.stderr)
    else:
        print(f"{k} differs", file=sys.stderr)
sys.exit(1 if bad else 0)
PY
done
done
echo "golden: all checks passed"
