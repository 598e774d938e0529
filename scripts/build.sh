#!/usr/bin/env bash
# Configures and builds backsub in build/ (Release). Used by run.sh and test.sh.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
source "$here/scripts/setup.sh"
jobs=$(nproc 2>/dev/null || echo 2)
log="$here/build/build.log"
mkdir -p "$here/build"
echo "backsub: building in build/ with $jobs jobs (generator Python: $BACKSUB_PYTHON; log: build/build.log)" >&2
if ! { cmake -S "$here" -B "$here/build" -DCMAKE_BUILD_TYPE=Release -DBACKSUB_PYTHON="$BACKSUB_PYTHON" &&
       cmake --build "$here/build" -j "$jobs"; } >"$log" 2>&1; then
  tail -n 40 "$log" >&2
  echo "backsub: the build failed; the whole log is in build/build.log" >&2
  exit 1
fi
