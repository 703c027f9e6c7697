#!/usr/bin/env bash
# Shared by run.sh and test.sh: install missing packages, configure and build in build/ (Release,
# optimized without NDEBUG: see README, "Known pitfalls").
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/setup.sh"
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$root/build" -j"$(nproc)" -- --no-print-directory >/dev/null
