#!/usr/bin/env bash
# The committed studies are reproducible: the cheapest state point of each study (one that
# starts from a random configuration) is re-run from its committed config.toml, and its
# observables must equal the committed summary.json bit for bit while the engine's version is
# unchanged — or agree within 4 combined errors after a deliberate change of the numbers.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh" "$1"
studies="$2"
[ -d "$studies" ] || fail "no studies directory $studies"
n=0
for study in "$studies"/*/; do
  ls "$study"/plan*.toml > /dev/null 2>&1 || continue
  read -r point command < <($py "$here/study_point.py" pick "$study") || fail "$study: no finished point to re-run"
  name=$(basename "$study")
  "$SHEARJAM" "$command" "$point/config.toml" --out "rerun-$name" --quiet > /dev/null 2> "err-$name.txt" \
    || fail "$name: re-run of $point failed: $(cat "err-$name.txt")"
  $py "$here/study_point.py" compare "$point/summary.json" "rerun-$name/summary.json" "$("$SHEARJAM" --version)" \
    || fail "$name: re-run of $point disagrees with the committed summary"
  n=$((n + 1))
done
[ $n -ge 2 ] || fail "only $n studies with plans found under $studies"
echo "studies: $n re-run, all checks passed"
