#!/usr/bin/env bash
# Set up, build, and run the whole test suite; exits non-zero when any test fails.
#   1 the CTest suite on the Release build (build/), against the Release Simbody that
#     scripts/setup.sh builds once per machine into the user's cache (the default every user gets)
#   2 the same suite built with AddressSanitizer + UndefinedBehaviorSanitizer (build-asan/), against
#     Debian's Simbody (the fallback, with Simbody's own checks compiled in),
#     less the valgrind tests (valgrind and ASan do not mix) and the whole-sweep byte checks (blas,
#     shipped_sweeps: minutes of flights that the Release stage has already compared), and crash_cli
#     (its plugins crash on purpose, which UBSan reports and stops first, and its LD_PRELOAD disk-full
#     shim cannot come before ASan's runtime), and elf (it checks the Release build's hardening, and
#     its LD_PRELOAD control library cannot come before ASan's runtime either)
#   3 the scene fuzzer (clang, libFuzzer + ASan + UBSan) for HB_FUZZ_SECONDS (default 30) seconds
# scripts/test.sh --quick runs step 1 only.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
jobs=$(nproc)
# stage_start NAME / stage_end: one line when a stage starts and one with its time when it ends.
stage_start() { stage_name=$1; stage_t0=$SECONDS; echo "== $1 =="; }
stage_end() { local t=$((SECONDS - stage_t0)); echo "test: $stage_name done in $((t / 60))m $((t % 60))s"; }
if [ "${1:-}" = "--quick" ]; then
  echo "test: --quick: the Release build and its tests only (the sanitizer and fuzzer stages are skipped)"
else
  echo "test: stages: Release build and tests, the same under ASan+UBSan (build-asan/), the scene fuzzer"
fi
stage_start "Release: build and tests"
"$root/scripts/setup.sh" --test   # also libopenblas0, the second BLAS tests/blas_test.sh flies under
"$root/scripts/build.sh"
(cd "$root/build" && ctest -j"$jobs" --output-on-failure --timeout 600 | tee "$root/build/ctest.log")
stage_end
# "N tests passed" from a ctest log (ctest prints "100% tests passed, 0 tests failed out of N").
count() { sed -n 's/.*tests passed, \([0-9]*\) tests failed out of \([0-9]*\).*/\2 \1/p' "$1" | tail -1; }
if [ "${1:-}" = "--quick" ]; then
  read -r total failed < <(count "$root/build/ctest.log")
  echo "release: $((total - failed)) passed, $failed failed"
  exit 0
fi

stage_start "sanitizers: build and tests under AddressSanitizer + UndefinedBehaviorSanitizer"
cmake -S "$root" -B "$root/build-asan" -DCMAKE_BUILD_TYPE=Release -DHB_SANITIZE=ON -DHB_SIMBODY=debian >/dev/null
cmake --build "$root/build-asan" -j"$jobs" -- --no-print-directory >/dev/null
# intercept_tls_get_addr=0: GCC 12's (and LLVM 14's) sanitizer runtime takes a dynamic TLS block that
# happens to start 16 bytes into a page for a pre-2.25 glibc header and reads garbage as its bounds;
# LeakSanitizer's exit check then dies ("Tracer caught signal 11"), now and then, in processes that
# dlopen (OSMesa, plugins). Without the interceptor those blocks are scanned as the heap blocks they are.
(cd "$root/build-asan" &&
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:intercept_tls_get_addr=0 \
  LSAN_OPTIONS="suppressions=$root/tests/sanitizers/lsan.supp" \
  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  ctest -j"$jobs" --output-on-failure --timeout 900 -E 'simbody_valgrind|shipped_sweeps|^blas$|^crash_cli$|^elf$' | tee "$root/build-asan/ctest.log")
stage_end

stage_start "fuzzer: the scene fuzzer for ${HB_FUZZ_SECONDS:-30} s"
"$root/tests/fuzz/run_fuzzer.sh" "${HB_FUZZ_SECONDS:-30}"
stage_end

# One closing line for the whole run: both suites' tests, and the fuzzer as one more (it passed, or
# set -e would have stopped us above).
read -r t1 f1 < <(count "$root/build/ctest.log")
read -r t2 f2 < <(count "$root/build-asan/ctest.log")
echo "all: $((t1 - f1 + t2 - f2 + 1)) passed, $((f1 + f2)) failed"
