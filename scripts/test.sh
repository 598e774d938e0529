#!/usr/bin/env bash
# Sets up what is missing, builds, and runs the whole test suite (C++ and Python, through ctest).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
source "$here/scripts/build.sh"
jobs=$(nproc 2>/dev/null || echo 2)
cd "$here/build"
exec ctest --output-on-failure -j "$jobs" "$@"
