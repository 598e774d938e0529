#!/usr/bin/env bash
# Instructions per derivative evaluation (valgrind callgrind, counted inside count_calls only)
# for each method over a few cells of the Fig. 4 grid; load-independent, unlike the timings.
#   bash bench/count_instructions.sh [build/bench/count_derivatives]
set -euo pipefail
exe=${1:-build/bench/count_derivatives}
calls=50
methods=(scalar sse2 avx2 ldlt householder_qr mj_forward)
cells=("0 0" "10 0" "0 10" "10 10" "50 50")
printf '| (Ns, Np) |'; for m in "${methods[@]}"; do printf ' %s |' "$m"; done; printf '\n'
printf '| --- |'; for m in "${methods[@]}"; do printf ' ---: |'; done; printf '\n'
out=$(mktemp)
trap 'rm -f "$out"' EXIT
for cell in "${cells[@]}"; do
  printf '| (%s) |' "${cell/ /, }"
  for m in "${methods[@]}"; do
    # shellcheck disable=SC2086
    valgrind --tool=callgrind --callgrind-out-file="$out" --toggle-collect='*count_calls*' \
      "$exe" "$m" $cell "$calls" >/dev/null 2>&1
    total=$(callgrind_annotate "$out" | awk '/PROGRAM TOTALS/ {gsub(",", "", $1); print $1}')
    printf ' %s |' "$(( total / calls ))"
  done
  printf '\n'
done
