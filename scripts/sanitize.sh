#!/usr/bin/env bash
# Builds the whole project with clang-14 under ASan + UBSan (float-cast-overflow included) and
# the scenario loader's libFuzzer target, in build-sanitize/ (the "sanitize" CMake preset), and
# runs the test suite there. Extra arguments go to ctest (e.g. -R 'cli\.|fuzz\.' for a subset);
# BACKSUB_SANITIZE_TARGETS="a b" builds only those targets (what CI does, to bound its time).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
export BACKSUB_SANITIZE=1
source "$here/scripts/setup.sh"
cd "$here"
log="$here/build-sanitize/build.log"
mkdir -p "$here/build-sanitize"
echo "backsub: sanitizer build in build-sanitize/ (log: build-sanitize/build.log)" >&2
targets=()
for t in ${BACKSUB_SANITIZE_TARGETS:-}; do targets+=(--target "$t"); done
if ! { cmake --preset sanitize && cmake --build --preset sanitize "${targets[@]}"; } >"$log" 2>&1; then
  tail -n 40 "$log" >&2
  echo "backsub: the sanitizer build failed; the whole log is in build-sanitize/build.log" >&2
  exit 1
fi
exec ctest --preset sanitize -j "$(nproc 2>/dev/null || echo 2)" "$@"
