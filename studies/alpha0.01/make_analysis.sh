#!/usr/bin/env bash
# Re-makes this study's analysis from the committed summaries (a minute; no simulation):
# analysis/ (report.md, fits.json, figures), the side-by-side table and the cost.
# Usage: studies/alpha0.01/make_analysis.sh [path/to/shearjam]
set -euo pipefail
cd "$(dirname "$0")"
sj=${1:-../../build/shearjam}
py=/usr/bin/python3
"$sj" analyze runs --config analysis.toml --out analysis
$py ../../scripts/paper_table.py analysis paper.json > analysis/paper-table.md
$py ../../scripts/study_cost.py runs | tee analysis/cost.txt
