#!/usr/bin/env bash
# Set up, build, and run the whole CTest suite; exits non-zero when any test fails.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/build.sh"
cd "$root/build"
ctest -j"$(nproc)" --output-on-failure --timeout 600
