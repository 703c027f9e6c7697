#!/usr/bin/env bash
# Nothing spins: a sweep at --jobs 1 uses one core, whichever BLAS Debian selects. The sweep (the
# issue's: two controllers, 8 x 6 tilts, 10 s flights, its maps drawn; about 3 s, so that a fixed
# 35 ms of the maps' gnuplot loading beside the flights and /usr/bin/time's 10 ms steps weigh 1 %,
# not 3 % as on the 1 s sweep of 4 x 4 tilts) runs under /usr/bin/time with the reference
# BLAS forced by LD_LIBRARY_PATH and with OpenBLAS forced, and (user + system) / wall must be at
# most 1.05 for each. The control shows the measure can fail: the same sweep at --jobs 2 (a second
# thread busy, as a spinning BLAS worker would be) must measure above 1.05 cores, or, on a machine
# too busy to give it a second core, at least 1.2 times the cores of --jobs 1. (The test runs alone,
# RUN_SERIAL.) OpenBLAS's own thread count, as summary.json records it, is checked too: 1, and the
# user's OPENBLAS_NUM_THREADS kept. A sweep's default --jobs counts the cores the process may use (taskset).
# Usage: cores_test.sh BUILD_DIR SOURCE_DIR
set -u
build=$(cd "$1" && pwd); src=$(cd "$2" && pwd)
hb=$build/hummingbird
tmp=$(mktemp -d); trap '[ -n "${HB_KEEP_TMP:-}" ] || rm -rf "$tmp"' EXIT
. "$src/tests/cli_lib.sh"
blas_dirs_present || exit 1
cat >"$tmp/cores.yaml" <<YAML
name: cores
scene: $src/scenes/hover.yaml
controllers: [lqr_hover, pd_hover]
vary:
  - key: initial_state.theta_deg[2]
    grid: {from: -35, to: 35, count: 8}
  - key: initial_state.theta_deg[1]
    grid: {from: -35, to: 35, count: 6}
success: {position: 0.05, angle: 0.05, by: 3.0}
YAML

# cores NAME LD_LIBRARY_PATH JOBS: the sweep's (user + sys) / wall, printed with its parts.
cores() {
  local name=$1 path=$2 jobs=$3
  env LD_LIBRARY_PATH="$path" /usr/bin/time -f "%e %U %S" -o "$tmp/$name.time" \
    "$hb" sweep "$tmp/cores.yaml" --set simulation.duration=10 --jobs "$jobs" --out "$tmp/$name" --quiet \
    >"$tmp/out" 2>"$tmp/err" || { fail "$name: sweep failed: $(cat "$tmp/err")"; echo 0; return; }
  read -r wall user sys <"$tmp/$name.time"
  awk -v w="$wall" -v u="$user" -v s="$sys" -v n="$name" \
    'BEGIN { printf "%.3f\n", (u + s) / w; printf "%s: wall %.2f s, user %.2f s, sys %.2f s: %.3f cores\n", n, w, u, s, (u + s) / w > "/dev/stderr" }'
}
below() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a <= b) }'; }

unset OPENBLAS_NUM_THREADS BLIS_NUM_THREADS OMP_NUM_THREADS
for name in reference openblas; do
  c=$(cores "$name" "$(blas_path "$name")" 1)
  one=$c
  below "$c" 1.05 && ok || fail "$name: --jobs 1 used $c cores (at most 1.05)"
  [ -n "$(ls "$tmp/$name"/plots/roa_*.png 2>/dev/null)" ] && ok || fail "$name: the sweep drew no map"
done
c=$(cores control "$(blas_path openblas)" 2)
if below "$c" 1.05 && below "$c" "$(awk -v a="$one" 'BEGIN { print 1.2 * a }')"; then
  fail "control: --jobs 2 measured $c cores against $one for --jobs 1: this test cannot see a second busy thread"
else ok; fi

# OpenBLAS's own thread count, as summary.json records it: 1, set before its constructor read it
# (platform/blas_threads.h), and the user's own OPENBLAS_NUM_THREADS kept when given.
threads_of() { /usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["provenance"]["numeric_environment"]["blas_threads"])' "$1"; }
hover() { env LD_LIBRARY_PATH="$(blas_path openblas)" "$@" "$hb" run "$src/scenes/hover.yaml" --set simulation.duration=0.1 \
  --out "$tmp/hover$#" --no-frames --no-movie --no-plots --quiet >/dev/null 2>"$tmp/err" || fail "hover: $(cat "$tmp/err")"; }
hover
[ "$(threads_of "$tmp/hover0/summary.json")" = 1 ] && ok || fail "OpenBLAS ran $(threads_of "$tmp/hover0/summary.json") threads, not 1"
hover OPENBLAS_NUM_THREADS=2
[ "$(threads_of "$tmp/hover1/summary.json")" = 2 ] && ok || fail "the user's OPENBLAS_NUM_THREADS=2 was not kept: $(threads_of "$tmp/hover1/summary.json")"

# A sweep's default --jobs is the cores this process may use, not the machine's: under `taskset -c 0`
# one; unpinned, as many as nproc counts (the control: more than one on a machine of several).
jobs_of() { /usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["jobs"])' "$1"; }
taskset -c 0 "$hb" sweep "$src/sweeps/tiny.yaml" --out "$tmp/pinned" --quiet >/dev/null 2>"$tmp/err" || fail "pinned sweep: $(cat "$tmp/err")"
[ "$(jobs_of "$tmp/pinned/sweep.json")" = 1 ] && ok || fail "under taskset -c 0 the sweep ran $(jobs_of "$tmp/pinned/sweep.json") jobs, not 1"
"$hb" sweep "$src/sweeps/tiny.yaml" --out "$tmp/unpinned" --quiet >/dev/null 2>"$tmp/err" || fail "unpinned sweep: $(cat "$tmp/err")"
[ "$(jobs_of "$tmp/unpinned/sweep.json")" = "$(nproc)" ] && ok || fail "unpinned, the sweep ran $(jobs_of "$tmp/unpinned/sweep.json") jobs, not $(nproc)"

echo "cores: $passes passed, $fails failed"
[ "$fails" -eq 0 ]
