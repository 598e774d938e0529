#!/usr/bin/env bash
# Sets up what is missing, builds, and simulates the built-in default scenario.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
source "$here/scripts/build.sh"
exec "$here/build/apps/backsub" simulate "$@"
