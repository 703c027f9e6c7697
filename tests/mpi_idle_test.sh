#!/usr/bin/env bash
# An idle MPI rank costs under 1 % of a core. `mpirun -n 2` flies a sweep of one flight: one rank
# flies it, the other has nothing to do and waits (for work, for rank 0's end, in MPI_Finalize).
# Each rank runs under /usr/bin/time; the idle rank's CPU seconds are taken for a short flight and a
# long one, and the difference over the difference in wall time (what waiting longer costs, start-up
# cancelled out) must be under 0.01. The control: the flying rank's, the same way, is above 0.1, ten
# times the bound (the measure sees a busy rank, even on a machine that gives it only part of a core). Skipped (passes, saying so) without mpirun or an MPI build.
# Usage: mpi_idle_test.sh BUILD_DIR SOURCE_DIR
set -u
build=$(cd "$1" && pwd); src=$(cd "$2" && pwd)
hb=$build/hummingbird
tmp=$(mktemp -d); trap '[ -n "${HB_KEEP_TMP:-}" ] || rm -rf "$tmp"' EXIT
. "$src/tests/cli_lib.sh"
if ! command -v mpirun >/dev/null || ! "$hb" --version | grep -q MPI; then
  echo "mpi_idle: no mpirun or no MPI build: skipped"; exit 0
fi
cat >"$tmp/one.yaml" <<YAML
name: one
scene: $src/scenes/hover.yaml
vary:
  - key: initial_state.theta_deg[2]
    grid: {from: 10, to: 10, count: 1}
success: {position: 0.05, angle: 0.05, by: 0.5}
YAML
mpi=(env "ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0" mpirun --allow-run-as-root --oversubscribe -n 2)

# fly NAME DURATION: the sweep, each rank timed into $tmp/NAME.<rank>.
fly() {
  "${mpi[@]}" sh -c 'exec /usr/bin/time -f "%e %U %S" -o "$0.$OMPI_COMM_WORLD_RANK" "$@"' "$tmp/$1" \
    "$hb" sweep "$tmp/one.yaml" --set simulation.duration="$2" --jobs 1 --out "$tmp/$1-out" --keep none --quiet \
    >"$tmp/out" 2>"$tmp/err" || fail "$1: mpirun failed: $(cat "$tmp/err")"
}
# cpu FILE / wall FILE: a rank's user + sys, and its wall seconds.
cpu() { awk '{printf "%.3f", $2 + $3}' "$1"; }
wall() { awk '{printf "%.3f", $1}' "$1"; }
fly short 1
fly long 1500
for f in short long; do
  for r in 0 1; do [ -s "$tmp/$f.$r" ] || { fail "$f: rank $r wrote no timing"; echo "mpi_idle: $passes passed, $fails failed"; exit 1; }; done
done
# The idle rank is the one with less CPU in the long sweep; it is compared with itself in the short one.
if awk -v a="$(cpu "$tmp/long.0")" -v b="$(cpu "$tmp/long.1")" 'BEGIN { exit !(a < b) }'; then idle=0 busy=1; else idle=1 busy=0; fi
share() {  # RANK: (cpu_long - cpu_short) / (wall_long - wall_short)
  awk -v cl="$(cpu "$tmp/long.$1")" -v cs="$(cpu "$tmp/short.$1")" -v wl="$(wall "$tmp/long.$1")" \
      -v ws="$(wall "$tmp/short.$1")" 'BEGIN { printf "%.4f", (cl - cs) / (wl - ws) }'
}
idle_share=$(share $idle); busy_share=$(share $busy)
echo "mpi_idle: idle rank $idle: $idle_share of a core while waiting $(awk -v a="$(wall "$tmp/long.$idle")" -v b="$(wall "$tmp/short.$idle")" 'BEGIN{printf "%.2f", a - b}') s longer; flying rank $busy: $busy_share"
awk -v s="$idle_share" 'BEGIN { exit !(s < 0.01) }' && ok || fail "the idle rank used $idle_share of a core (under 0.01 expected)"
awk -v s="$busy_share" 'BEGIN { exit !(s > 0.1) }' && ok || fail "control: the flying rank measured $busy_share of a core (above 0.1 expected): the measure cannot see a busy rank"
echo "mpi_idle: $passes passed, $fails failed"
[ "$fails" -eq 0 ]
