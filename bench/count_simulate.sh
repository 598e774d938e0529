#!/usr/bin/env bash
# Instructions per RK4 derivative evaluation inside `backsub simulate` (valgrind callgrind), the
# integrator's bookkeeping (stage vectors, step sizes, the output callback: diagnostics and the
# drift at every output) included. The whole command is counted for the scenario cut to STEPS
# and to 2 STEPS steps of its dt; the difference over 4 STEPS evaluations cancels the start-up,
# the loading and the summary. Load-independent, unlike a timing.
#   bash bench/count_simulate.sh [build/apps/backsub] [SCENARIO.json] [STEPS] [-- simulate options]
# Defaults: build/apps/backsub, scenarios/default.json (the (10, 10) spacecraft), 1000 steps.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
exe=${1:-build/apps/backsub}
scenario=${2:-$here/scenarios/default.json}
steps=${3:-1000}
shift $(($# < 3 ? $# : 3))
[[ ${1:-} == -- ]] && shift
py=${BACKSUB_PYTHON:-/usr/bin/python3}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
count() {  # count N [options]: the command's instructions for an N-step run
  local n=$1
  shift
  "$py" - "$scenario" "$n" "$tmp/s$n.json" <<'PY'
import json, sys
doc = json.load(open(sys.argv[1]))
sim = doc["simulation"]
if sim.get("integrator", "rk4") != "rk4":
    sys.exit("count_simulate: the scenario's integrator must be rk4")
sim["duration"] = int(sys.argv[2]) * sim["dt"]
json.dump(doc, open(sys.argv[3], "w"))
PY
  valgrind --tool=callgrind --callgrind-out-file="$tmp/cg$n.out" "$exe" simulate "$tmp/s$n.json" "$@" \
    >"$tmp/out$n.txt" 2>/dev/null
  grep -q "^steps *$n " "$tmp/out$n.txt" || { echo "count_simulate: expected $n steps" >&2; cat "$tmp/out$n.txt" >&2; exit 1; }
  callgrind_annotate "$tmp/cg$n.out" | awk '/PROGRAM TOTALS/ {gsub(",", "", $1); print $1}'
}
a=$(count "$steps" "$@")
b=$(count $((2 * steps)) "$@")
echo "$(basename "$scenario"), $steps and $((2 * steps)) steps: $a and $b instructions;" \
  "$(( (b - a) / (4 * steps) )) per RK4 derivative evaluation"
