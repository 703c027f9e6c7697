#!/usr/bin/env bash
# Builds the fuzzers with clang (libFuzzer + ASan + UBSan) in build-fuzz/ and runs each for SECONDS
# seconds (default 60): the scene reader seeded with scenes/*.yaml and tests/fuzz/regressions/*, the
# sweep reader with sweeps/*.yaml and tests/fuzz/sweep_regressions/*; exits non-zero on any finding.
# HB_BUILD_JOBS sets the build's parallel jobs (default: all cores).
# Usage: tests/fuzz/run_fuzzer.sh [SECONDS]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
seconds=${1:-60}
cmake -S "$root" -B "$root/build-fuzz" -DHB_FUZZ=ON -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 -DHB_SIMBODY=debian >/dev/null
cmake --build "$root/build-fuzz" --target scene_fuzzer sweep_fuzzer -j"${HB_BUILD_JOBS:-$(nproc)}" -- --no-print-directory >/dev/null
corpus=$(mktemp -d)
trap 'rm -rf "$corpus"' EXIT
mkdir -p "$corpus/scene" "$corpus/sweep"
cp "$root"/scenes/*.yaml "$root"/tests/fuzz/regressions/* "$corpus/scene/"
cp "$root"/sweeps/*.yaml "$corpus/sweep/"
cp "$root"/tests/fuzz/sweep_regressions/* "$corpus/sweep/" 2>/dev/null || true
cd "$root/build-fuzz"
# intercept_tls_get_addr=0: as in scripts/test.sh's sanitizer stage.
# -max_len: scene and sweep files are small; -timeout: a single input taking 5 s is a hang.
for target in scene sweep; do
  echo "-- ${target}_fuzzer, $seconds s"
  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 ASAN_OPTIONS=detect_leaks=1:intercept_tls_get_addr=0 \
    ./tests/fuzz/${target}_fuzzer -max_total_time="$seconds" -max_len=4096 -timeout=5 -print_final_stats=1 \
    "$corpus/$target" 2>&1 | tail -12
done
