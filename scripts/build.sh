#!/usr/bin/env bash
# Shared by run.sh and test.sh: install missing packages, configure and build in build/ (Release,
# with NDEBUG exactly when Simbody has it: see docs/reliability.md, "Known pitfalls"). Shows one line per stage and the build's
# own progress lines; the full output is kept in build/build.log and shown when something fails.
#
# It builds against the Release Simbody that scripts/setup.sh makes once per machine (CMake finds it
# in the user's cache and compiles with NDEBUG to match). scripts/build.sh --debian-simbody builds
# against Debian's package instead, and skips that Simbody build.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
dir=build
case "${1:-}" in
  "" | --release-simbody)  # --release-simbody: the default now, accepted for older instructions
    "$root/scripts/setup.sh"
    config=(-DCMAKE_BUILD_TYPE=Release -DHB_SIMBODY=auto)
    what="Release, against the Release Simbody in the user's cache" ;;
  --debian-simbody)
    "$root/scripts/setup.sh" --debian-simbody
    config=(-DCMAKE_BUILD_TYPE=Release -DHB_SIMBODY=debian)
    what="Release without NDEBUG, against Debian's Simbody" ;;
  *) echo "build: unknown option '$1' (expected --debian-simbody)" >&2; exit 2 ;;
esac
mkdir -p "$root/$dir"
log="$root/$dir/build.log"
echo "build: configuring $dir/ ($what)" >&2
if ! cmake -S "$root" -B "$root/$dir" "${config[@]}" >"$log" 2>&1; then
  cat "$log" >&2
  exit 1
fi
# Which Simbody CMake took (the Release one, or Debian's with its notice).
sed -n -E 's/^(-- )?Hummingbird: (.*Simbody.*)/build: \2/p' "$log" >&2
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
