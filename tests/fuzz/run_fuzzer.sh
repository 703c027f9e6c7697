#!/usr/bin/env bash
# Builds the scene fuzzer with clang (libFuzzer + ASan + UBSan) in build-fuzz/ and runs it for
# SECONDS seconds (default 60) seeded with scenes/*.yaml and tests/fuzz/regressions/*; exits non-zero
# on any finding. HB_BUILD_JOBS sets the build's parallel jobs (default: all cores).
# Usage: tests/fuzz/run_fuzzer.sh [SECONDS]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
seconds=${1:-60}
cmake -S "$root" -B "$root/build-fuzz" -DHB_FUZZ=ON -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 >/dev/null
cmake --build "$root/build-fuzz" --target scene_fuzzer -j"${HB_BUILD_JOBS:-$(nproc)}" -- --no-print-directory >/dev/null
corpus=$(mktemp -d)
trap 'rm -rf "$corpus"' EXIT
cp "$root"/scenes/*.yaml "$root"/tests/fuzz/regressions/* "$corpus/"
cd "$root/build-fuzz"
# -max_len: scenes are small; -timeout: a single input taking 5 s is a hang.
UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 ASAN_OPTIONS=detect_leaks=1 \
  ./tests/fuzz/scene_fuzzer -max_total_time="$seconds" -max_len=4096 -timeout=5 -print_final_stats=1 \
  "$corpus" 2>&1 | tail -25
