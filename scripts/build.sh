#!/usr/bin/env bash
# Configures and builds backsub in build/ (Release). Used by run.sh and test.sh.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
source "$here/scripts/setup.sh"
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S "$here" -B "$here/build" -DCMAKE_BUILD_TYPE=Release -DBACKSUB_PYTHON="$BACKSUB_PYTHON" >/dev/null
cmake --build "$here/build" -j "$jobs" >/dev/null
