#!/usr/bin/env bash
# Golden summaries: two fixed short runs (tests/golden/*.toml) must reproduce the committed
# summary.json (minus performance) exactly — every observable, error, contact-angle array. A
# change of the engine's numbers shows here first; update the files only deliberately
# (tests/golden/README.md says how and why the bits last changed).
source "$(dirname "${BASH_SOURCE[0]}")/common.sh" "$1"
golden="$2"
for c in rods disks; do
  "$SHEARJAM" run "$golden/$c.toml" --out "$c" --quiet > /dev/null || fail "$c run"
  $py - "$golden/$c.summary.json" "$c/summary.json" <<'PY' || fail "$c: summary differs from the golden file"
import json, sys
a = json.load(open(sys.argv[1]))
b = json.load(open(sys.argv[2]))
b.pop("performance")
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
echo "golden: all checks passed"
