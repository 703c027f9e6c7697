#!/usr/bin/env bash
# Shared by run.sh and test.sh: install missing packages, configure and build in build/ (Release,
# optimized without NDEBUG: see README, "Known pitfalls"). Shows one line per stage and the build's
# own progress lines; the full output is kept in build/build.log and shown when something fails.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/setup.sh"
mkdir -p "$root/build"
log="$root/build/build.log"
echo "build: configuring build/ (Release, without NDEBUG)" >&2
if ! cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release >"$log" 2>&1; then
  cat "$log" >&2
  exit 1
fi
[ -x "$root/build/hummingbird" ] || echo "build: compiling; a first build takes about 4 minutes on 2 cores" >&2
set +e
cmake --build "$root/build" -j"$(nproc)" -- --no-print-directory 2>&1 | tee -a "$log" |
  awk '/^\[ *[0-9]+%\] (Building|Linking)/ { print "build: " $0; fflush() }' >&2
status=${PIPESTATUS[0]}
set -e
if [ "$status" -ne 0 ]; then
  echo "build: failed; the errors (all of it is in $log):" >&2
  grep -E -A6 'error|Error' "$log" | head -80 >&2
  exit "$status"
fi
echo "build: done" >&2
