#!/usr/bin/env bash
# Look at the HTML report in a real browser: headless Chromium renders it (the page is built by
# JavaScript) and saves a screenshot. Usage: tools/check_report.sh [REPORT.html] [SHOT.png]
set -euo pipefail
report=$(realpath "${1:-results/report.html}")
shot=${2:-results/report_screenshot.png}
command -v chromium >/dev/null || { echo "check_report: chromium missing (./setup.sh --report-check installs it)" >&2; exit 1; }
[ -f "$report" ] || { echo "check_report: no $report (run: snakemake --report $report)" >&2; exit 1; }
chromium --headless --no-sandbox --disable-gpu --hide-scrollbars --window-size=1400,1000 \
  --virtual-time-budget=15000 --screenshot="$(realpath -m "$shot")" "file://$report" 2>/dev/null
echo "check_report: $shot"
