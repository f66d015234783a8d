#!/usr/bin/env bash
# Every row of tests/bad_inputs.tsv through `shearjam run`: exit status 2, a one-line message
# containing the expected text, no output directory created, and an existing run directory
# given as --out left exactly as it was.
table="$2"
source "$(dirname "${BASH_SOURCE[0]}")/common.sh" "$1"

printf '[system]\nN = 32\nalpha = 1.0\nphi = 0.6\n[shear]\nrate = 1e-2\nstrain = 0.2\ndiscard = 0.1\n' > ok.toml
"$SHEARJAM" run ok.toml --out existing --quiet > /dev/null || fail "good run"
before=$(fingerprint existing)
n=0
while IFS= read -r line; do
  case "$line" in \#*|"") continue ;; esac
  # split on tabs by hand: read would merge the empty middle field (tab is IFS whitespace)
  toml=${line%%$'\t'*}
  rest=${line#*$'\t'}
  sets=${rest%%$'\t'*}
  message=${rest#*$'\t'}
  n=$((n + 1))
  printf '%b\n' "$toml" > bad.toml
  args=()
  IFS=';' read -ra kv <<< "$sets"
  for s in "${kv[@]}"; do [ -n "$s" ] && args+=(--set "$s"); done
  for out in "new$n" existing; do
    set +e
    "$SHEARJAM" run bad.toml "${args[@]}" --out "$out" --quiet > /dev/null 2> err.txt
    rc=$?
    set -e
    [ $rc -eq 2 ] || fail "row $n ($toml | $sets): exit $rc"
    grep -qF -- "$message" err.txt || fail "row $n: message '$(cat err.txt)' lacks '$message'"
    [ "$(wc -l < err.txt)" -eq 1 ] || fail "row $n: message is not one line"
  done
  [ ! -e "new$n" ] || fail "row $n: bad input created the output directory"
  [ "$(fingerprint existing)" = "$before" ] || fail "row $n: bad input changed an existing run"
done < "$table"
[ $n -ge 30 ] || fail "only $n rows read"

# bad command lines
for args in "run" "run ok.toml --bogus" "frobnicate" "run ok.toml --set"; do
  set +e; "$SHEARJAM" $args > /dev/null 2>&1; rc=$?; set -e
  [ $rc -eq 2 ] || fail "'$args': exit $rc"
done
echo "bad input: $n rows checked"
