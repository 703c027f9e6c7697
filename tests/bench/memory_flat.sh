#!/bin/sh
# Peak memory against the flight's length (docs/performance.md, "Memory"): the hover flight of
# scenes/hover.yaml as `run --no-frames --no-movie --no-plots` and as the one flight of a sweep, at
# 1e3 samples (10 s) and at 1e5 samples (1000 s, --set simulation.duration=1000). Each figure is the
# median of RUNS (default 3) peak resident set sizes ("Maximum resident set size" of /usr/bin/time);
# the sweep runs without gnuplot on PATH (no maps), so its figure is the sweep process's own. What the
# issue asks: the 1e5-sample peak at most 1.2 times the 1e3-sample one. Prints both and the ratio;
# exits 1 when a ratio is above 1.2. Not a test (a 1e5-sample flight takes seconds): run it by hand.
#   tests/bench/memory_flat.sh [BUILD_DIR] [RUNS]
set -eu
src=$(cd "$(dirname "$0")/../.." && pwd)
build=$(cd "${1:-$src/build}" && pwd)
runs=${2:-3}
hb=$build/hummingbird
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT INT TERM

# The median of RUNS peak RSS (KiB) of the command.
peak() {
  : >"$tmp/peaks"
  i=0
  while [ "$i" -lt "$runs" ]; do
    rm -rf "$tmp/out"
    if ! /usr/bin/time -f %M -o "$tmp/kb" "$@" >"$tmp/log" 2>&1; then
      echo "memory_flat: failed: $*" >&2
      cat "$tmp/log" >&2
      exit 2
    fi
    tail -n 1 "$tmp/kb" >>"$tmp/peaks"
    i=$((i + 1))
  done
  sort -n "$tmp/peaks" | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'
}

cat >"$tmp/one.yaml" <<EOF
name: one
scene: $src/scenes/hover.yaml
vary:
  - key: initial_state.theta_deg[1]
    grid: {from: 20, to: 20, count: 1}
success: {position: 0.01, angle: 0.01, by: 5}
EOF
mkdir "$tmp/bin"  # A PATH without gnuplot: the sweep draws no maps.

run_peak() {
  peak "$hb" run "$src/scenes/hover.yaml" --out "$tmp/out" --no-frames --no-movie --no-plots --quiet \
    --set simulation.duration="$1"
}
sweep_peak() {
  peak env PATH="$tmp/bin" "$hb" sweep "$tmp/one.yaml" --out "$tmp/out" --jobs 1 --quiet --keep "$2" \
    --set simulation.duration="$1"
}

status=0
report() {
  ratio=$(awk -v a="$2" -v b="$3" 'BEGIN { printf "%.3f", b / a }')
  printf '%-46s 1e3 samples %7d KiB   1e5 samples %7d KiB   ratio %s\n' "$1" "$2" "$3" "$ratio"
  awk -v r="$ratio" 'BEGIN { exit !(r > 1.2) }' && status=1
  return 0
}
echo "median of $runs runs each, $(uptime | sed 's/.*load/load/')"
report "run --no-frames --no-movie --no-plots" "$(run_peak 10)" "$(run_peak 1000)"
report "sweep, one flight (--jobs 1)" "$(sweep_peak 10 failures)" "$(sweep_peak 1000 failures)"
report "the same with --keep all (its state.csv kept)" "$(sweep_peak 10 all)" "$(sweep_peak 1000 all)"
exit $status
