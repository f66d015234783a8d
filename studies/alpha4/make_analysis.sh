#!/usr/bin/env bash
# Re-makes this study's analysis from the committed summaries (a minute; no simulation):
# analysis/ (report.md, fits.json, figures), the side-by-side table, the seed check, the
# time-step table and the cost. Usage: studies/alpha4/make_analysis.sh [path/to/shearjam]
set -euo pipefail
cd "$(dirname "$0")"
sj=${1:-../../build/shearjam}
py=/usr/bin/python3
dirs=(runs)
for d in runs-n1024 runs-seeds; do [ -d "$d" ] && dirs+=("$d"); done
"$sj" analyze "${dirs[@]}" --config analysis.toml --out analysis
$py ../../scripts/paper_table.py analysis paper.json > analysis/paper-table.md
$py ../../scripts/seed_check.py analysis > analysis/seeds.md
$py ../../scripts/finite_size_table.py analysis > analysis/finite-size.md
if [ -d runs-dt ]; then $py ../../scripts/dt_table.py runs-dt > analysis/dt.md; fi
$py ../../scripts/study_cost.py runs runs-* | tee analysis/cost.txt
