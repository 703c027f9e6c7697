#!/usr/bin/env bash
# The sweep's scaling on this machine, as docs/sweeps.md states it, in paired runs:
#   threads: a 96-flight sweep (roa_tilt's two controllers over 8 x 6 tilts within +-35 deg, 10 s
#            flights), --jobs 2 against --jobs 1;
#   MPI:     a 288-flight sweep (12 x 12 tilts), `mpirun -n 2 --jobs 1` against --jobs 1.
# Each pair runs one after the other (A B A B ...), so a drift in the machine's speed moves both;
# the ratio is taken pair by pair and its median printed, with the median wall of each command.
# A pair is kept only when every core ran a short pinned flight within 5 % of the fastest just before
# and just after it (even_cores); the line says how many were dropped. Also printed: each core's speed at the start and the end (cores, below); the serial part of a run,
# the process's wall less the flights' (sweep.json's wall_time_s covers input to results; the rest is
# start-up, the maps and the end); and the load.
# Not a test: run it by hand on a quiet machine.
#   tests/bench/sweep_scaling.sh [--blas system|reference|openblas] [PAIRS]   (default system, 5)
# --blas forces that BLAS/LAPACK with LD_LIBRARY_PATH (Debian's folders), as tests/blas_test.sh does.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
hb="$root/build/hummingbird"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$root/tests/cli_lib.sh"  # blas_path: the folders that force one BLAS, as the tests force them
blas=system
if [ "${1:-}" = "--blas" ]; then blas=$2; shift 2; fi
case $blas in
  system) ;;
  reference | openblas) LD_LIBRARY_PATH=$(blas_path "$blas"); export LD_LIBRARY_PATH ;;
  *) echo "sweep_scaling: --blas $blas: expected system, reference or openblas" >&2; exit 2 ;;
esac
pairs=${1:-5}
# tilts N: roa_tilt with N x M tilts within +-35 deg (every flight whole, both controllers).
tilts() {
  sed -e "0,/count: 33/s//count: $1/" -e "s/count: 33/count: $2/" -e 's/from: -80, to: 80/from: -35, to: 35/' \
    -e "s|scene: ../scenes/hover.yaml|scene: $root/scenes/hover.yaml|" "$root/sweeps/roa_tilt.yaml"
}
tilts 8 6 >"$tmp/s96.yaml"
tilts 4 2 >"$tmp/s8.yaml"
tilts 12 12 >"$tmp/s288.yaml"
mpi=(mpirun --allow-run-as-root --oversubscribe -n 2)

# run NAME SWEEP JOBS [LAUNCHER...]: one run; appends its wall and its serial part to $tmp/NAME.
run() {
  local name=$1 sweep=$2 jobs=$3; shift 3
  local out="$tmp/out-$name" start end
  rm -rf "$out"
  start=$(date +%s.%N)
  "$@" "$hb" sweep "$sweep" --jobs "$jobs" --out "$out" --quiet --keep none >/dev/null
  end=$(date +%s.%N)
  /usr/bin/python3 -c 'import json,sys; w=float(sys.argv[2])-float(sys.argv[1]); f=json.load(open(sys.argv[3]))["wall_time_s"]; print(f"{w:.3f} {w-f:.3f}")' \
    "$start" "$end" "$out/sweep.json" >>"$tmp/$name"
}
median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
# spread: the slowest of the numbers read over the fastest.
spread() { sort -g | awk 'NR == 1 { fast = $1 } { slow = $1 } END { print slow / fast }'; }
# pinned_wall CORE SWEEP [NAME=VALUE...]: the seconds SWEEP takes at --jobs 1 pinned to CORE
# (taskset), with those variables set.
pinned_wall() {
  local core=$1 sweep=$2 s
  shift 2
  rm -rf "$tmp/out-pinned"
  s=$(date +%s%N)
  taskset -c "$core" env "$@" "$hb" sweep "$sweep" --jobs 1 --out "$tmp/out-pinned" --quiet --keep none \
    >/dev/null 2>&1
  awk -v ns=$(($(date +%s%N) - s)) 'BEGIN { printf "%.2f\n", ns / 1e9 }'
}
# even_cores: whether every core flies 8 of the sweep's flights (--jobs 1 pinned, no maps: no gnuplot
# on PATH) within 5 % of the fastest: with one core a fraction f slower, --jobs 2 cannot beat
# 1 + 1/(1 + f) (1.95x at 5 %; a slowed core here is 10-60 % slower, and this 0.3 s probe varies
# by 1 %). A short process is no probe: a 70 ms `run` on core 1 here takes 10 % longer than on
# core 0 while the flights take 2 % longer. Checked before and after each pair: a pair during which
# a core was slowed (see cores, below) measures the machine, not the program, and is flown again
# (up to PAIRS times more).
even_cores() {
  local k worst
  worst=$(for ((k = 0; k < $(nproc); k++)); do pinned_wall $k "$tmp/s8.yaml" PATH=/nonexistent; done | spread)
  awk -v s="$worst" 'BEGIN { exit !(s <= 1.05) }' || return 1
  echo "$worst" >>"$tmp/spread"  # The checks passed, for the ceiling they allow.
}
# pair A B SWEEP: PAIRS runs of each in turn (B, then A), then the line for A against B.
pair() {
  local a=$1 b=$2 sweep=$3 kept=0 dropped=0 probe=0
  : >"$tmp/$a"; : >"$tmp/$b"; : >"$tmp/spread"
  command -v taskset >/dev/null && probe=1
  while ((kept < pairs && dropped <= pairs)); do
    if ((probe)) && ! even_cores; then dropped=$((dropped + 1)); continue; fi
    run "$b" "$sweep" 1
    case $a in
      jobs2) run "$a" "$sweep" 2 ;;
      mpi2) run "$a" "$sweep" 1 "${mpi[@]}" ;;
    esac
    if ((probe)) && ! even_cores; then
      sed -i '$d' "$tmp/$a" "$tmp/$b"
      dropped=$((dropped + 1))
      continue
    fi
    kept=$((kept + 1))
  done
  if ((kept == 0)); then
    echo "$a: no pair kept: the cores differed by more than 5 % every time ($dropped tries); no figure" >&2
    return 0
  fi
  local ratio wa wb sa sb
  ratio=$(paste -d' ' "$tmp/$b" "$tmp/$a" | awk '{print $1 / $3}' | median)
  wa=$(cut -d' ' -f1 "$tmp/$a" | median); wb=$(cut -d' ' -f1 "$tmp/$b" | median)
  sa=$(cut -d' ' -f2 "$tmp/$a" | median); sb=$(cut -d' ' -f2 "$tmp/$b" | median)
  printf '%-5s %3d flights: %.2fx --jobs 1 (median of %d paired ratios, %d pairs dropped for uneven cores); wall %.2f s against %.2f s; serial part %.2f s against %.2f s\n' \
    "$a" "$(($(wc -l <"$tmp/out-$a/results.csv") - 1))" "$ratio" "$kept" "$dropped" "$wa" "$wb" "$sa" "$sb"
  # The most two cores allow when the slower is slower by the median spread of the checks passed.
  local f
  [ -s "$tmp/spread" ] && f=$(median <"$tmp/spread") &&
    printf '      cores within %.1f %% of each other (median of the checks kept): at most %.2fx on 2 cores\n' \
      "$(awk -v f="$f" 'BEGIN { print 100 * (f - 1) }')" "$(awk -v f="$f" 'BEGIN { print 1 + 1 / f }')"
  return 0
}
# cores: the 96-flight --jobs 1 pinned to each core in turn (taskset). On a virtual machine a core can
# be slower than the others for a while (its host core shared with a busy neighbour: here one core
# took 5.1 s against 3.2 s for an hour); --jobs 2 then cannot reach 2x whatever the program does, so
# the line says so rather than leave the ratio to be read as the program's.
cores() {
  local line="" walls="" k w
  for ((k = 0; k < $(nproc); k++)); do
    w=$(pinned_wall $k "$tmp/s96.yaml")
    line+=" core $k ${w} s;"
    walls+="$w"$'\n'
  done
  printf 'cores (%s, --jobs 1 pinned):%s slowest/fastest %.2f\n' "$1" "$line" "$(printf '%s' "$walls" | spread)"
}
echo "sweep_scaling: BLAS $blas, $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg) at the start"
command -v taskset >/dev/null && cores "at the start"
pair jobs2 jobs1 "$tmp/s96.yaml"
if "$hb" --version | grep -q MPI && command -v mpirun >/dev/null; then
  pair mpi2 jobs1 "$tmp/s288.yaml"
fi
command -v taskset >/dev/null && cores "at the end"
echo "sweep_scaling: load $(cut -d' ' -f1-3 /proc/loadavg) at the end"
