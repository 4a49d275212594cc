#!/usr/bin/env bash
# bench-motornet.sh [BIN] [VENV]: the plant-only benchmark of docs/PERFORMANCE.md,
# musclelab's plant (`bench --plant`, one arm) beside MotorNet 0.3.0's arm26
# (scripts/bench-motornet.py, batch 1 and 8,192), each on one thread. Makes the
# virtualenv VENV (default ./motornet-venv; outside the work tree is best) with
# motornet 0.3.0 and torch from the package index if it has not got them.
# Run it on an idle machine: it times wall clock.
set -euo pipefail
BIN=${1:-target/release/musclelab}
VENV=${2:-motornet-venv}
if [ ! -x "$VENV/bin/python" ] || ! "$VENV/bin/python" -c 'import motornet' 2>/dev/null; then
  python3 -m venv "$VENV"
  "$VENV/bin/pip" install --quiet motornet==0.3.0
fi
echo "## musclelab"
"$BIN" bench --plant --steps 2000000
echo "## MotorNet"
"$VENV/bin/python" "$(dirname "$0")/bench-motornet.py" 2000 1
"$VENV/bin/python" "$(dirname "$0")/bench-motornet.py" 200 8192
