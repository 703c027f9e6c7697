#!/usr/bin/env bash
# Shared by run.sh and test.sh: install missing packages, configure and build in build/ (Release,
# optimized without NDEBUG: see docs/reliability.md, "Known pitfalls"). Shows one line per stage and the build's
# own progress lines; the full output is kept in build/build.log and shown when something fails.
#
# scripts/build.sh --release-simbody builds in build-fast/ against the Simbody 3.7 Release build that
# `scripts/setup.sh --release-simbody` makes, compiling everything with NDEBUG to match it.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
dir=build
config=(-DCMAKE_BUILD_TYPE=Release)
what="Release, without NDEBUG"
if [ "${1:-}" = "--release-simbody" ]; then
  "$root/scripts/setup.sh" --release-simbody
  dir=build-fast
  config+=(-DHB_SIMBODY_NDEBUG=ON -DSimbody_DIR="$root/.deps/simbody-3.7-release/lib/cmake/simbody")
  what="Release with NDEBUG, against Simbody 3.7 Release in .deps/"
elif [ -n "${1:-}" ]; then
  echo "build: unknown option '$1' (expected --release-simbody)" >&2
  exit 2
else
  "$root/scripts/setup.sh"
fi
mkdir -p "$root/$dir"
log="$root/$dir/build.log"
echo "build: configuring $dir/ ($what)" >&2
if ! cmake -S "$root" -B "$root/$dir" "${config[@]}" >"$log" 2>&1; then
  cat "$log" >&2
  exit 1
fi
[ -x "$root/$dir/hummingbird" ] || echo "build: compiling; a first build takes about 4 minutes on 2 cores" >&2
set +e
# sed -u, not awk: Debian's awk is mawk, which reads its input in blocks and so showed the first
# progress lines minutes late, in batches.
cmake --build "$root/$dir" -j"$(nproc)" -- --no-print-directory 2>&1 | tee -a "$log" |
  sed -u -n -E 's/^(\[ *[0-9]+%\] (Building|Linking).*)/build: \1/p' >&2
status=${PIPESTATUS[0]}
set -e
if [ "$status" -ne 0 ]; then
  echo "build: failed; the errors (all of it is in $log):" >&2
  grep -E -A6 'error|Error' "$log" | head -80 >&2
  exit "$status"
fi
echo "build: done" >&2
