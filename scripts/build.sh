#!/usr/bin/env bash
# Configures and builds backsub in build/ (Release). Used by run.sh and test.sh.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
source "$here/scripts/setup.sh"
jobs=$(nproc 2>/dev/null || echo 2)
# No link-time optimization: pybind11 would otherwise add it to the Python module, whose link then
# takes minutes on two cores; the derivative path lives in the library, compiled without it.
log="$here/build/build.log"
mkdir -p "$here/build"
echo "backsub: building in build/ with $jobs jobs (generator Python: $BACKSUB_PYTHON; log: build/build.log)" >&2
if ! { cmake -S "$here" -B "$here/build" -DCMAKE_BUILD_TYPE=Release -DBACKSUB_PYTHON="$BACKSUB_PYTHON" \
         -DCMAKE_INTERPROCEDURAL_OPTIMIZATION=OFF &&
       cmake --build "$here/build" -j "$jobs"; } >"$log" 2>&1; then
  tail -n 40 "$log" >&2
  echo "backsub: the build failed; the whole log is in build/build.log" >&2
  exit 1
fi
