#!/usr/bin/env bash
# The sweep's scaling on this machine, as docs/sweeps.md states it: the same sweep with --jobs 1, --jobs 2
# and (when built with MPI) mpirun -n 2 --jobs 1, each run REPEATS times in turn (1, 2, mpi, 1, 2,
# mpi, ...), the median wall time of each, and the ratios of flights per second against --jobs 1.
# Not a test: run it by hand on a quiet machine.
#   tests/bench/sweep_scaling.sh [SWEEP.yaml] [REPEATS]   (default sweeps/tiny.yaml scaled up, 3)
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
hb="$root/build/hummingbird"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
sweep=${1:-}
if [ -z "$sweep" ]; then
  # 2 x 64 flights of 10 s from tilts inside the LQR's region, both controllers: every flight whole.
  sed -e 's/from: -80, to: 80, count: 33/from: -35, to: 35, count: 8/' "$root/sweeps/roa_tilt.yaml" |
    sed -e "s|scene: ../scenes/hover.yaml|scene: $root/scenes/hover.yaml|" >"$tmp/scaling.yaml"
  sweep="$tmp/scaling.yaml"
fi
repeats=${2:-3}
flights=
declare -A times
kinds=("jobs1" "jobs2")
"$hb" --version | grep -q MPI && command -v mpirun >/dev/null && kinds+=("mpi2")
for ((r = 0; r < repeats; r++)); do
  for k in "${kinds[@]}"; do
    case $k in
      jobs1) cmd=("$hb" sweep "$sweep" --jobs 1) ;;
      jobs2) cmd=("$hb" sweep "$sweep" --jobs 2) ;;
      mpi2) cmd=(mpirun --allow-run-as-root --oversubscribe -n 2 "$hb" sweep "$sweep" --jobs 1) ;;
    esac
    start=$(date +%s.%N)
    "${cmd[@]}" --out "$tmp/$k" --quiet --keep none >/dev/null
    end=$(date +%s.%N)
    times[$k]+="$(awk -v a="$start" -v b="$end" 'BEGIN {printf "%.3f", b - a}') "
    flights=$(($(wc -l <"$tmp/$k/results.csv") - 1))
  done
done
median() { tr ' ' '\n' | grep . | sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
echo "sweep: $sweep, $flights flights, $repeats runs each, $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
base=$(echo "${times[jobs1]}" | median)
for k in "${kinds[@]}"; do
  m=$(echo "${times[$k]}" | median)
  printf '%-6s median %7.2f s wall (runs: %s) %7.2f flights/s  %.2fx jobs1\n' "$k" "$m" "${times[$k]% }" \
    "$(awk -v f="$flights" -v m="$m" 'BEGIN {print f / m}')" "$(awk -v b="$base" -v m="$m" 'BEGIN {print b / m}')"
done
