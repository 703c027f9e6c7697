#!/usr/bin/env bash
# `hummingbird sweep` end to end: results.csv byte-identical for --jobs 1 and --jobs 2; a sweep stopped
# by SIGINT and then resumed equals an uninterrupted one; a diverging flight is counted, not lost;
# every bad sweep file exits 2 naming file, line and key and leaves no result; --keep failures; the
# plots (a region-of-attraction map, a 1-axis plot, a scatter) and a sweep without gnuplot on PATH.
# Usage: sweep_cli_test.sh BUILD_DIR SOURCE_DIR
set -u
build=$1; src=$2
hb="$build/hummingbird"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$src/tests/cli_lib.sh"

# A base scene of short flights from rest at the origin, and a 3 x 3 grid of initial tilts.
cat >"$tmp/base.yaml" <<'YAML'
name: base
initial_state: {o: [0.2, 0, 0], theta: [0, 0, 0]}
simulation: {duration: 2, dt: 0.01}
YAML
cat >"$tmp/grid.yaml" <<'YAML'
name: grid
scene: base.yaml
vary:
  - key: initial_state.theta_deg[2]
    grid: {from: -60, to: 60, count: 4}
  - key: initial_state.theta_deg[1]
    grid: {from: -60, to: 60, count: 4}
success: {position: 0.05, angle: 0.05, by: 1.8}
YAML

# --- Identity: the split over threads changes nothing ----------------------------------------------
expect_status 0 "jobs 1" -- "$hb" sweep "$tmp/grid.yaml" --jobs 1 --out "$tmp/j1" --quiet
expect_status 0 "jobs 2" -- "$hb" sweep "$tmp/grid.yaml" --jobs 2 --out "$tmp/j2" --quiet
cmp -s "$tmp/j1/results.csv" "$tmp/j2/results.csv" && ok || fail "results.csv differs between --jobs 1 and --jobs 2"
[ "$(($(wc -l <"$tmp/j1/results.csv") - 1))" -eq 16 ] && ok || fail "jobs 1: expected 16 rows"
whole_rows "jobs 1" "$tmp/j1/results.csv"
awk -F, 'NR>1 && $1 != NR-2 {exit 1}' "$tmp/j1/results.csv" && ok || fail "rows not in index order"
grep -q '"status": "completed"' "$tmp/j1/sweep.json" && ok || fail "sweep.json: status"
# --keep failures (the default): flights/<i>/ for exactly the failed rows.
want=$(awk -F, 'NR>1 && ($5 != "completed" || $7 != 1) {print $1}' "$tmp/j1/results.csv" | sort -n | tr '\n' ' ')
got=$(ls "$tmp/j1/flights" 2>/dev/null | sort -n | tr '\n' ' ')
[ "$want" = "$got" ] && ok || fail "--keep failures: flights/ holds '$got', failures are '$want'"
for i in $got; do [ -s "$tmp/j1/flights/$i/state.csv" ] && [ -s "$tmp/j1/flights/$i/summary.json" ] && ok || fail "flights/$i incomplete"; done
expect_status 0 "keep none" -- "$hb" sweep "$tmp/grid.yaml" --jobs 2 --out "$tmp/j2" --quiet --keep none
[ ! -e "$tmp/j2/flights" ] && ok || fail "--keep none wrote flights/"

# --- Interrupted, then resumed, equals uninterrupted ------------------------------------------------
# (env --default-signal: a script's background job inherits SIGINT ignored, and hummingbird keeps it so.)
env --default-signal=INT "$hb" sweep "$tmp/grid.yaml" --jobs 1 --out "$tmp/int" --quiet --keep all >"$tmp/out" 2>"$tmp/err" &
pid=$!
for _ in $(seq 300); do
  [ "$(ls "$tmp"/.int.partial-*/flights 2>/dev/null | wc -l)" -ge 3 ] && break; sleep 0.05
done
kill -INT $pid; wait $pid; code=$?
[ "$code" -eq 130 ] && ok || fail "SIGINT: exit $code, expected 130; $(cat "$tmp/err")"
grep -q '"status": "interrupted"' "$tmp/int/sweep.json" && ok || fail "interrupted: sweep.json status"
rows=$(($(wc -l <"$tmp/int/results.csv") - 1))
[ "$rows" -ge 3 ] && [ "$rows" -lt 16 ] && ok || fail "interrupted: $rows rows, expected some but not all"
whole_rows "interrupted" "$tmp/int/results.csv"
grep -q ',interrupted,' "$tmp/int/results.csv" && fail "an interrupted flight was written as a result" || ok
[ ! -e "$tmp/int/plots" ] && ok || fail "interrupted: wrote plots/ (a map of a part would pass for the whole)"
expect_status 0 "resume" -- "$hb" sweep "$tmp/grid.yaml" --jobs 2 --out "$tmp/int" --quiet --resume --keep all
cmp -s "$tmp/j1/results.csv" "$tmp/int/results.csv" && ok || fail "resumed results.csv differs from the uninterrupted one"
[ "$(ls "$tmp/int/flights" | wc -l)" -eq 16 ] && ok || fail "resume: flights/ of the first part lost"
grep -q "\"resumed\": $rows" "$tmp/int/sweep.json" && ok || fail "resume: sweep.json resumed count"
# A resume of another sweep into the same folder is refused.
sed 's/count: 4}/count: 3}/' "$tmp/grid.yaml" >"$tmp/grid2.yaml"
sed -i 's/name: grid/name: grid2/' "$tmp/grid2.yaml"
expect_status 2 "resume another sweep" -- "$hb" sweep "$tmp/grid2.yaml" --out "$tmp/int" --quiet --resume
expect_message "resume another sweep" "another sweep"

# --- Killed outright (SIGKILL), then resumed, equals uninterrupted ---------------------------------
# Rank 0 journals every finished row in its staging folder; --resume takes them from a dead run's.
journal_rows() { cat "$tmp"/."$1".partial-*/journal.csv 2>/dev/null | tail -n +3 | wc -l; }
"$hb" sweep "$tmp/grid.yaml" --jobs 1 --out "$tmp/kill" --quiet --keep all >"$tmp/out" 2>"$tmp/err" &
pid=$!
for _ in $(seq 300); do [ "$(journal_rows kill)" -ge 3 ] && break; sleep 0.05; done
kill -KILL $pid; wait $pid 2>/dev/null
kept=$(journal_rows kill)
[ "$kept" -ge 3 ] && [ "$kept" -lt 16 ] && ok || fail "SIGKILL: journal holds $kept rows, expected some but not all"
[ ! -e "$tmp/kill/results.csv" ] && ok || fail "SIGKILL: a results.csv was put in place"
expect_status 0 "resume after SIGKILL" -- "$hb" sweep "$tmp/grid.yaml" --jobs 2 --out "$tmp/kill" --quiet --resume --keep all
cmp -s "$tmp/j1/results.csv" "$tmp/kill/results.csv" && ok || fail "resumed after SIGKILL: results.csv differs from the uninterrupted one"
grep -q "\"resumed\": $kept" "$tmp/kill/sweep.json" && ok || fail "resume after SIGKILL: resumed is not $kept: $(grep resumed "$tmp/kill/sweep.json")"
[ "$(ls "$tmp/kill/flights" | wc -l)" -eq 16 ] && ok || fail "resume after SIGKILL: flights/ incomplete"
ls -d "$tmp"/.kill.partial-* >/dev/null 2>&1 && fail "resume after SIGKILL: the dead run's staging folder is left" || ok
[ ! -e "$tmp/kill/journal.csv" ] && ok || fail "the journal was left in the results"
# Without --resume the dead run's journal is not taken: every flight is flown again.
"$hb" sweep "$tmp/grid.yaml" --jobs 1 --out "$tmp/kill2" --quiet >/dev/null 2>&1 &
pid=$!
for _ in $(seq 300); do [ "$(journal_rows kill2)" -ge 2 ] && break; sleep 0.05; done
kill -KILL $pid; wait $pid 2>/dev/null
expect_status 0 "rerun after SIGKILL" -- "$hb" sweep "$tmp/grid.yaml" --jobs 2 --out "$tmp/kill2" --quiet
grep -q '"resumed": 0' "$tmp/kill2/sweep.json" && ok || fail "a run without --resume took the journal"
cmp -s "$tmp/j1/results.csv" "$tmp/kill2/results.csv" && ok || fail "rerun after SIGKILL differs"

# --- Across MPI ranks ---------------------------------------------------------------------------------
# mpirun as root in CI needs --allow-run-as-root; two ranks on a small machine need --oversubscribe.
if command -v mpirun >/dev/null && "$hb" --version | grep -q "MPI"; then
  # Under the sanitizer suite, LeakSanitizer is off for the ranks only: Open MPI's components leak at
  # exit from modules already unloaded, which LSan can neither name nor suppress. ASan and UBSan stay
  # on; our own code's leaks are checked on the same paths by the one-process sweeps above.
  mpi=(env "ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0"
       mpirun --allow-run-as-root --oversubscribe -n 2)
  expect_status 0 "mpirun -n 2" -- "${mpi[@]}" "$hb" sweep "$tmp/grid.yaml" --jobs 1 --out "$tmp/m2" --quiet --keep all
  cmp -s "$tmp/j1/results.csv" "$tmp/m2/results.csv" && ok || fail "results.csv differs between --jobs 1 and mpirun -n 2"
  grep -q '"ranks": 2' "$tmp/m2/sweep.json" && ok || fail "mpirun: sweep.json does not say 2 ranks"
  grep -q '"mpi": "Open MPI' "$tmp/m2/sweep.json" && ok || fail "mpirun: sweep.json does not name the MPI library"
  # Kept flights of both ranks (odd indices are rank 1's) reach rank 0 whole and identical.
  expect_status 0 "jobs 1 keep all" -- "$hb" sweep "$tmp/grid.yaml" --jobs 1 --out "$tmp/j1all" --quiet --keep all
  [ "$(cd "$tmp/m2/flights" && md5sum */state.csv | sort -k2)" = "$(cd "$tmp/j1all/flights" && md5sum */state.csv | sort -k2)" ] \
    && ok || fail "mpirun: flights/*/state.csv differ from --jobs 1"
  [ "$(ls "$tmp/m2/flights" | wc -l)" -eq 16 ] && ok || fail "mpirun: flights/ lacks some flights"
  expect_status 0 "mpirun -n 2 jobs 2" -- "${mpi[@]}" "$hb" sweep "$tmp/grid.yaml" --jobs 2 --out "$tmp/m22" --quiet
  cmp -s "$tmp/j1/results.csv" "$tmp/m22/results.csv" && ok || fail "results.csv differs for mpirun -n 2 --jobs 2"
  # Hummingbird asks Open MPI for its ob1 messaging layer, yet a user's choice stands: this machine
  # has none of the cm layer's transports, so `--mca pml cm` makes MPI_Init fail, as Open MPI says.
  "${mpi[@]}" --mca pml cm "$hb" sweep "$tmp/grid.yaml" --jobs 1 --out "$tmp/mcm" --quiet >"$tmp/out" 2>&1
  [ $? -ne 0 ] && grep -q "PML cm cannot be selected" "$tmp/out" && [ ! -e "$tmp/mcm" ] && ok \
    || fail "mpirun --mca pml cm: the user's messaging layer was not the one taken: $(tail -3 "$tmp/out")"
  # Bad input: every rank refuses it, one message, exit 2, no folder.
  printf 'name: bad\nscene: base.yaml\nvary:\n  - {key: initial_state.nope, grid: {from: 0, to: 1, count: 2}}\n' >"$tmp/mpibad.yaml"
  expect_status 2 "mpirun bad sweep" -- "${mpi[@]}" "$hb" sweep "$tmp/mpibad.yaml" --out "$tmp/mpibad" --quiet
  [ "$(grep -c 'initial_state.nope' "$tmp/err")" -eq 1 ] && ok || fail "mpirun bad sweep: expected one message: $(cat "$tmp/err")"
  [ ! -e "$tmp/mpibad" ] && ok || fail "mpirun bad sweep: left an output folder"
  # A stop (SIGTERM to mpirun, which passes it to every rank) keeps the finished flights of both.
  "${mpi[@]}" "$hb" sweep "$tmp/grid.yaml" --jobs 1 --out "$tmp/mint" --quiet --keep all >"$tmp/out" 2>"$tmp/err" &
  pid=$!
  for _ in $(seq 300); do [ "$(journal_rows mint)" -ge 4 ] && break; sleep 0.05; done
  kill -TERM $pid; wait $pid; code=$?
  [ "$code" -ne 0 ] && ok || fail "mpirun SIGTERM: exit 0"
  expect_status 0 "mpirun resume" -- "${mpi[@]}" "$hb" sweep "$tmp/grid.yaml" --jobs 1 --out "$tmp/mint" --quiet --resume --keep all
  cmp -s "$tmp/j1/results.csv" "$tmp/mint/results.csv" && ok || fail "mpirun: resumed after SIGTERM differs from uninterrupted"
  grep -q '"resumed": 0,' "$tmp/mint/sweep.json" && fail "mpirun SIGTERM: nothing was kept" || ok
  # A rank killed outright: mpirun ends the job; the rows rank 0 received are kept for --resume.
  "${mpi[@]}" "$hb" sweep "$tmp/grid.yaml" --jobs 1 --out "$tmp/mkill" --quiet --keep all >"$tmp/out" 2>"$tmp/err" &
  pid=$!
  for _ in $(seq 300); do [ "$(journal_rows mkill)" -ge 4 ] && break; sleep 0.05; done
  rank1=$(pgrep -P $pid -f "sweep $tmp/grid.yaml" | sort -n | tail -1)
  kill -KILL "$rank1"; wait $pid; code=$?
  [ "$code" -ne 0 ] && ok || fail "mpirun with a killed rank: exit 0"
  grep -q "rank 1" "$tmp/err" && ok || fail "mpirun with a killed rank: not reported: $(cat "$tmp/err")"
  expect_status 0 "mpirun resume after a dead rank" -- "${mpi[@]}" "$hb" sweep "$tmp/grid.yaml" --jobs 1 --out "$tmp/mkill" --quiet --resume --keep all
  cmp -s "$tmp/j1/results.csv" "$tmp/mkill/results.csv" && ok || fail "mpirun: resumed after a dead rank differs from uninterrupted"
  [ "$(ls "$tmp/mkill/flights" | wc -l)" -eq 16 ] && ok || fail "mpirun: resumed after a dead rank: flights/ incomplete"
else
  echo "SKIPPED: MPI sweeps (no mpirun on PATH, or hummingbird built without MPI)"
fi

# --- A diverging flight is a failure, not lost ------------------------------------------------------
cat >"$tmp/diverge.yaml" <<'YAML'
name: diverge
scene: base.yaml
controllers: [lqr_hover, hover_feedforward]
vary:
  - key: initial_state.theta_deg[1]
    grid: {from: 0, to: 40, count: 2}
  - key: limits.speed
    grid: {from: 1, to: 100, count: 2}
success: {position: 0.3, angle: 0.05, by: 1.5}
YAML
expect_status 0 "diverge" -- "$hb" sweep "$tmp/diverge.yaml" --out "$tmp/div" --quiet
[ "$(($(wc -l <"$tmp/div/results.csv") - 1))" -eq 8 ] && ok || fail "diverge: expected 8 rows"
grep -q '^6,hover_feedforward,40,1,diverged,diverged,0,' "$tmp/div/results.csv" && ok || fail "diverge: flight 6 not diverged: $(cat "$tmp/div/results.csv")"
[ -d "$tmp/div/flights/6" ] && ok || fail "diverge: flights/6 not kept"
grep -q '"diverged": ' "$tmp/div/sweep.json" && ok || fail "diverge: sweep.json counts lack diverged"
grep -q '^4,hover_feedforward,0,1,completed,success,1,' "$tmp/div/results.csv" && ok || fail "diverge: hover from rest should succeed"

# --- Every verdict: success, near miss, far, crashed, diverged, error -------------------------------
# hover_feedforward from 40 degrees sinks into a ground 0.6 m below (crashed), trips limits.speed = 5
# without one (diverged), or drifts 13 m away (far: over 10 x 0.15 m); level, it stays 0.2 m off
# (near miss); update_error stops at t = 0.5 s (error) unless it crashes first.
cat >"$tmp/vbase.yaml" <<'YAML'
name: vbase
initial_state: {o: [0.2, 0, 0], theta: [0, 0, 0]}
simulation: {duration: 2, dt: 0.01}
ground: {height: 0.6}
YAML
cat >"$tmp/verdicts.yaml" <<YAML
name: verdicts
scene: vbase.yaml
controllers: [lqr_hover, hover_feedforward, $build/tests/faulty_plugins/update_error.so]
vary:
  - key: initial_state.theta_deg[1]
    grid: {from: 0, to: 40, count: 2}
  - key: ground.height
    grid: {from: 0.6, to: 1000, count: 2}
  - key: limits.speed
    grid: {from: 5, to: 100, count: 2}
success: {position: 0.15, angle: 0.05, by: 1.5}
YAML
expect_status 0 "verdicts" -- "$hb" sweep "$tmp/verdicts.yaml" --out "$tmp/verdicts" --quiet
head -1 "$tmp/verdicts/results.csv" | grep -q ',limits.speed,status,verdict,success,settle_time,' && ok \
  || fail "verdicts: header $(head -1 "$tmp/verdicts/results.csv")"
for want in '^0,lqr_hover,0,0.6,5,completed,success,1,' '^8,hover_feedforward,0,0.6,5,completed,near_miss,0,' \
  '^12,hover_feedforward,40,0.6,5,crashed,crashed,0,' '^14,hover_feedforward,40,1000,5,diverged,diverged,0,' \
  '^15,hover_feedforward,40,1000,100,completed,far,0,' '^16,update_error,0,0.6,5,controller_error,error,0,'; do
  grep -q "$want" "$tmp/verdicts/results.csv" && ok || fail "verdicts: no row $want: $(cat "$tmp/verdicts/results.csv")"
done
# The far flight's final_position_error is over 10 x 0.15 m; the near miss's within.
awk -F, '$1 == 15 { exit !($10 > 1.5) }' "$tmp/verdicts/results.csv" && ok || fail "verdicts: far is not far"
awk -F, '$1 == 8 { exit !($10 <= 1.5) }' "$tmp/verdicts/results.csv" && ok || fail "verdicts: near miss is not near"
# sweep.json counts every verdict, zeros included, in all and per controller; they add up to the rows.
verdicts=$(sed -n '/^  "verdicts": {/,/^  }/p' "$tmp/verdicts/sweep.json" | tr -d ' \n')
[ "$verdicts" = '"verdicts":{"crashed":4,"diverged":1,"error":6,"far":1,"near_miss":4,"success":8},' ] && ok \
  || fail "verdicts: sweep.json counts $verdicts"
grep -A14 '"hover_feedforward": {' "$tmp/verdicts/sweep.json" | tr -d ' \n' | grep -q '"verdicts":{"crashed":2,"diverged":1,"error":0,"far":1,"near_miss":4,"success":0}' \
  && ok || fail "verdicts: per controller: $(grep -A12 '"hover_feedforward": {' "$tmp/verdicts/sweep.json")"

# --- A hung controller: the flight is a controller_error, the sweep stops with what is done ---------
printf 'name: b\nsimulation: {duration: 1, dt: 0.01}\ncontroller: {time_limit: 0.3}\n' >"$tmp/base_hang.yaml"
cat >"$tmp/hang.yaml" <<YAML
name: hang
scene: base_hang.yaml
controllers: [lqr_hover, $build/tests/faulty_plugins/slow.so]
vary:
  - key: initial_state.theta_deg[1]
    grid: {from: 0, to: 10, count: 3}
YAML
expect_status 1 "hung controller" -- "$hb" sweep "$tmp/hang.yaml" --out "$tmp/hang" --quiet --jobs 1
expect_message "hung controller" "did not return within controller.time_limit = 0.3 s"
grep -q '^3,slow,0,controller_error,error,0,' "$tmp/hang/results.csv" && ok || fail "hung: flight 3 not recorded: $(cat "$tmp/hang/results.csv")"
grep -q '"status": "stopped"' "$tmp/hang/sweep.json" && ok || fail "hung: sweep.json status"

# --- Plots: a map for a 2-axis grid, success and settle time for 1 axis, a scatter for random -------
# png_ok NAME FILE: a whole PNG (it ends in the IEND chunk) of more than 10 kB (not blank).
png_ok() {
  if [ ! -f "$2" ]; then fail "$1: no $2"; return; fi
  [ "$(tail -c 8 "$2" | head -c 4)" = IEND ] && ok || fail "$1: $2 is not a whole PNG"
  [ "$(wc -c <"$2")" -gt 10240 ] && ok || fail "$1: $2 is only $(wc -c <"$2") bytes"
}
if command -v gnuplot >/dev/null; then
  expect_status 0 "tiny" -- "$hb" sweep "$src/sweeps/tiny.yaml" --out "$tmp/tiny" --quiet
  png_ok "tiny" "$tmp/tiny/plots/roa_lqr_hover.png"
  grep -q '"plots/roa_lqr_hover.png"' "$tmp/tiny/sweep.json" && ok || fail "tiny: sweep.json lacks the plot"
  grep -q "plots/" "$tmp/out" && ok || fail "tiny: outputs line lacks plots/: $(cat "$tmp/out")"
  [ ! -s "$tmp/err" ] && ok || fail "tiny: warnings: $(cat "$tmp/err")"
  cat >"$tmp/one.yaml" <<'YAML'
name: one
scene: base.yaml
controllers: [lqr_hover, pd_hover]
vary:
  - key: initial_state.theta_deg[1]
    grid: {from: -60, to: 60, count: 5}
success: {position: 0.05, angle: 0.05, by: 1.8}
YAML
  expect_status 0 "1 axis" -- "$hb" sweep "$tmp/one.yaml" --out "$tmp/one" --quiet
  png_ok "1 axis" "$tmp/one/plots/sweep_lqr_hover.png"
  png_ok "1 axis" "$tmp/one/plots/sweep_pd_hover.png"
  cat >"$tmp/random.yaml" <<'YAML'
name: random
scene: base.yaml
samples: 12
seed: 1
vary:
  - {key: "initial_state.o[0]", uniform: [-1, 1]}
  - {key: "initial_state.theta_deg[1]", uniform: [-60, 60]}
  - {key: "initial_state.w[2]", uniform: [-1, 1]}
success: {position: 0.05, angle: 0.05, by: 1.8}
YAML
  expect_status 0 "random" -- "$hb" sweep "$tmp/random.yaml" --out "$tmp/random" --quiet
  png_ok "random" "$tmp/random/plots/scatter_lqr_hover.png"
else
  echo "sweep_cli: gnuplot not on PATH, plot checks skipped"
fi
# Without gnuplot on PATH the sweep still succeeds, with a warning and no plots/.
mkdir -p "$tmp/nognuplot"
for tool in sh cat ls; do ln -sf "$(command -v $tool)" "$tmp/nognuplot/$tool"; done
PATH="$tmp/nognuplot" command -v gnuplot >/dev/null && fail "nognuplot: gnuplot still on PATH" || ok
expect_status 0 "no gnuplot" -- env PATH="$tmp/nognuplot" "$hb" sweep "$src/sweeps/tiny.yaml" --out "$tmp/nogp" --quiet
expect_message "no gnuplot" "warning: gnuplot is not on PATH; no sweep plots"
[ -s "$tmp/nogp/results.csv" ] && [ -s "$tmp/nogp/sweep.json" ] && ok || fail "no gnuplot: results missing"
[ ! -e "$tmp/nogp/plots" ] && ok || fail "no gnuplot: left a plots/ folder"

# --- Bad sweep files: exit 2, one message naming file, line and key, no result ----------------------
bad() { # NAME MESSAGE SWEEP-TEXT
  printf '%s\n' "$3" >"$tmp/bad_$1.yaml"
  expect_status 2 "bad $1" -- "$hb" sweep "$tmp/bad_$1.yaml" --out "$tmp/out_$1" --quiet
  expect_message "bad $1" "bad_$1.yaml:"
  expect_message "bad $1" "$2"
  [ ! -e "$tmp/out_$1/results.csv" ] && [ ! -e "$tmp/out_$1/sweep.json" ] && ok || fail "bad $1: left a result"
}
bad unknown "4:1: sucess: unknown key 'sucess' (did you mean 'success'?)" "$(printf 'scene: base.yaml\nvary:\n  - {key: vehicle.mass, grid: {from: 0.4, to: 0.6, count: 3}}\nsucess: {by: 1}\n')"
bad schema "3:11: vary[0].key: vehicle.mas: the scene refuses it: unknown key 'mas' (did you mean 'mass'?)" "$(printf 'scene: base.yaml\nvary:\n  - {key: vehicle.mas, grid: {from: 0.4, to: 0.6, count: 3}}\n')"
bad list "vary[0].key: initial_state.o: initial_state.o is a list, not a number" "$(printf 'scene: base.yaml\nvary:\n  - {key: initial_state.o, grid: {from: 0, to: 1, count: 3}}\n')"
bad empty "2:7: vary: is empty" "$(printf 'scene: base.yaml\nvary: []\n')"
bad count0 "vary[0].grid.count: expected a whole number from 1 to" "$(printf 'scene: base.yaml\nvary:\n  - {key: vehicle.mass, grid: {from: 0.4, to: 0.6, count: 0}}\n')"
bad count_cap "vary[0].grid.count: expected a whole number from 1 to 100000" "$(printf 'scene: base.yaml\nvary:\n  - {key: vehicle.mass, grid: {from: 0.4, to: 0.6, count: 1e9}}\n')"
bad noseed "seed: random axes need a seed" "$(printf 'scene: base.yaml\nsamples: 10\nvary:\n  - {key: vehicle.mass, uniform: [0.4, 0.6]}\n')"
bad noscene "1:8: scene: the base scene is refused: " "$(printf 'scene: nope.yaml\nvary:\n  - {key: vehicle.mass, grid: {from: 0.4, to: 0.6, count: 3}}\n')"
bad duplicate "4:1: scene: duplicate key 'scene' (first at line 1)" "$(printf 'scene: base.yaml\nvary:\n  - {key: vehicle.mass, grid: {from: 0.4, to: 0.6, count: 3}}\nscene: base.yaml\n')"
bad mixed "vary: mixes grid and random axes" "$(printf 'scene: base.yaml\nseed: 1\nsamples: 4\nvary:\n  - {key: vehicle.mass, grid: {from: 0.4, to: 0.6, count: 3}}\n  - {key: vehicle.kF, uniform: [1e-5, 2e-5]}\n')"
bad total "more than the 1000000 a sweep may have" "scene: base.yaml
vary:
  - key: initial_state.o[0]
    grid: {from: 0, to: 1, count: 1000}
  - key: initial_state.o[1]
    grid: {from: 0, to: 1, count: 1001}"

bad plugin_key "vary[0].key: 'controller.plugin' cannot be varied" "$(printf 'scene: base.yaml\nvary:\n  - {key: controller.plugin, grid: {from: 1, to: 2, count: 2}}\n')"
bad long_key "vary[0].key: expected a scene key of at most 200 characters" "$(printf 'scene: base.yaml\nvary:\n  - key: controller.config.%s\n    grid: {from: 0, to: 1, count: 2}\n' "$(printf 'a.%.0s' $(seq 300))b")"
# Two controllers that report the same name could not be told apart in the results: refused.
cp "$build/plugins/lqr_hover.so" "$tmp/lqr_copy.so"
printf 'scene: base.yaml\ncontrollers: [lqr_hover, %s]\nvary:\n  - {key: vehicle.mass, grid: {from: 0.45, to: 0.55, count: 2}}\n' "$tmp/lqr_copy.so" >"$tmp/dupname.yaml"
expect_status 2 "same controller name twice" -- "$hb" sweep "$tmp/dupname.yaml" --out "$tmp/out_dupname" --quiet
expect_message "same controller name twice" "has the same name as controllers[0]"
# A flight that ends before success.by has no window to judge: not a success.
printf 'scene: base.yaml\nvary:\n  - key: simulation.duration\n    grid: {from: 0.1, to: 1, count: 2}\nsuccess: {position: 0.5, angle: 0.5, by: 0.9}\n' >"$tmp/short.yaml"
expect_status 0 "flight shorter than by" -- "$hb" sweep "$tmp/short.yaml" --out "$tmp/out_short" --quiet
awk -F, 'NR==2 { exit !($4 == "completed" && $5 == "near_miss" && $6 == "0") }' "$tmp/out_short/results.csv" && ok || fail "a flight shorter than by counted: $(sed -n 2p "$tmp/out_short/results.csv")"
# create() is held to controller.time_limit in a sweep too.
printf 'scene: base.yaml\ncontrollers: [%s]\nvary:\n  - {key: vehicle.mass, grid: {from: 0.45, to: 0.55, count: 2}}\n' "$build/tests/faulty_plugins/slow_create.so" >"$tmp/slowcreate.yaml"
sed 's/^controller:.*//' "$tmp/base.yaml" >"$tmp/base_tl.yaml"; printf 'controller: {time_limit: 0.5}\n' >>"$tmp/base_tl.yaml"
sed -i "s/^scene: base.yaml/scene: base_tl.yaml/" "$tmp/slowcreate.yaml"
t0=$(date +%s)
expect_status 2 "sweep create() time limit" -- timeout 30 "$hb" sweep "$tmp/slowcreate.yaml" --out "$tmp/out_slowcreate" --quiet
expect_message "sweep create() time limit" "create() did not return within controller.time_limit = 0.5 s"
[ $(( $(date +%s) - t0 )) -lt 10 ] && ok || fail "sweep create() time limit: not enforced in time"


# --- One spelling, one meaning --------------------------------------------------------------------
bad dup_theta "5:10: vary[1].key: 'initial_state.theta[0]' sets the same scene value as 'initial_state.theta_deg[0]' (vary[0], line 3)" "$(printf 'scene: base.yaml\nvary:\n  - key: initial_state.theta_deg[0]\n    grid: {from: 0, to: 1, count: 2}\n  - key: initial_state.theta[0]\n    grid: {from: 0, to: 1, count: 2}\n')"
bad dup_index "'initial_state.o[00]' sets the same scene value as 'initial_state.o[0]' (vary[0], line 3)" "$(printf 'scene: base.yaml\nvary:\n  - {key: "initial_state.o[0]", grid: {from: 0, to: 1, count: 2}}\n  - {key: "initial_state.o[00]", grid: {from: 0, to: 1, count: 2}}\n')"
bad dup_scale "'plant.vehicle.mass_scale' sets the same scene value as 'plant.vehicle.mass'" "$(printf 'scene: base.yaml\nvary:\n  - {key: plant.vehicle.mass, grid: {from: 0.4, to: 0.6, count: 2}}\n  - {key: plant.vehicle.mass_scale, grid: {from: 1, to: 2, count: 2}}\n')"
bad count1 "4:27: vary[0].grid.to: count 1 flies from alone, yet to (0.6) differs from from (0.4)" "$(printf 'scene: base.yaml\nvary:\n  - key: vehicle.mass\n    grid: {from: 0.4, to: 0.6, count: 1}\n')"
bad seed53 "seed: expected a whole number from 0 to 9007199254740992, got '9007199254740993'" "$(printf 'scene: base.yaml\nseed: 9007199254740993\nsamples: 2\nvary:\n  - {key: vehicle.mass, uniform: [0.4, 0.6]}\n')"
bad huge "vary[0].grid.from: '1e309' is outside what a double can hold" "$(printf 'scene: base.yaml\nvary:\n  - {key: vehicle.mass, grid: {from: 1e309, to: 0.6, count: 2}}\n')"
bad tiny "vary[0].uniform[1]: '1e-999' is too small for a double" "$(printf 'scene: base.yaml\nseed: 1\nsamples: 2\nvary:\n  - {key: vehicle.mass, uniform: [0, 1e-999]}\n')"
expect_status 2 "sweep --out empty" -- "$hb" sweep "$tmp/grid.yaml" --out "" --quiet
expect_message "sweep --out empty" "--out: expected a folder name, got an empty text"
for j in abc "" 2x nan 0x; do
  expect_status 2 "--jobs '$j'" -- "$hb" sweep "$tmp/grid.yaml" --jobs "$j" --out "$tmp/out_jobs" --quiet
  expect_message "--jobs '$j'" "--jobs: '$j' is not a number; expected a whole number of threads from 1 to 1024"
done
expect_status 2 "--jobs 1.5" -- "$hb" sweep "$tmp/grid.yaml" --jobs 1.5 --out "$tmp/out_jobs" --quiet
expect_message "--jobs 1.5" "'1.5' is not a whole number"
for j in 0 -1 5000 1e9; do
  expect_status 2 "--jobs $j" -- "$hb" sweep "$tmp/grid.yaml" --jobs "$j" --out "$tmp/out_jobs" --quiet
  expect_message "--jobs $j" "'$j' is out of range"
done
# Grid values are the decimals the grid means; a plant block value an axis overrides is not recorded
# as flown in sweep.json.
printf 'scene: base.yaml\nvary:\n  - {key: plant.vehicle.mass, grid: {from: 0.5, to: 0.62, count: 7}}\nplant:\n  vehicle: {mass_scale: 2, kF_scale: 1.1}\nsuccess: {position: 1, angle: 1, by: 1}\n' >"$tmp/decimals.yaml"
expect_status 0 "decimal grid" -- "$hb" sweep "$tmp/decimals.yaml" --out "$tmp/out_decimals" --quiet --jobs 2
[ "$(cut -d, -f3 "$tmp/out_decimals/results.csv" | tr '\n' ' ')" = "plant.vehicle.mass 0.5 0.52 0.54 0.56 0.58 0.6 0.62 " ] \
  && ok || fail "grid decimals: $(cut -d, -f3 "$tmp/out_decimals/results.csv" | tr '\n' ' ')"
python3 - "$tmp/out_decimals/sweep.json" <<'PY' && ok || fail "sweep.json plant: $(cat "$tmp/out_decimals/sweep.json")"
import json, sys
p = json.load(open(sys.argv[1]))["sweep"]["plant"]
assert "mass_scale" not in p["vehicle"], p
assert p["vehicle"]["kF_scale"] == "1.1", p
assert p["overridden"]["mass_scale"] == {"given": "2", "varied_by": ["plant.vehicle.mass"]}, p
PY
# A wind axis on a base without aero: a warning naming the axis and aero.
printf 'scene: base.yaml\nvary:\n  - {key: "wind.velocity[0]", grid: {from: 0, to: 2, count: 2}}\n' >"$tmp/calm.yaml"
printf 'wind: {velocity: [0, 0, 0]}\n' | cat "$tmp/base.yaml" - >"$tmp/calm_base.yaml"; sed -i 's/^scene: base.yaml/scene: calm_base.yaml/' "$tmp/calm.yaml"
expect_status 0 "wind axis without aero" -- "$hb" sweep "$tmp/calm.yaml" --out "$tmp/out_calm" --quiet
expect_message "wind axis without aero" "calm.yaml:3: vary[0].key: wind.velocity[0] has no effect without aero:"
# Installed: the shipped sweeps and scenes are found from any folder, and a sweep's scenes/... too.
if cmake --install "$build" --prefix "$tmp/prefix" >"$tmp/install.log" 2>&1; then
  [ -s "$tmp/prefix/share/hummingbird/sweeps/tiny.yaml" ] && ok || fail "sweeps/ not installed"
  mkdir -p "$tmp/away"
  (cd "$tmp/away" && "$tmp/prefix/bin/hummingbird" sweep sweeps/tiny.yaml --out "$tmp/out_inst" --quiet >"$tmp/out" 2>"$tmp/err") \
    && ok || fail "installed sweeps/tiny.yaml: $(cat "$tmp/err")"
  [ "$(($(wc -l <"$tmp/out_inst/results.csv") - 1))" -eq 9 ] && ok || fail "installed tiny: rows"
  printf 'scene: scenes/hover.yaml\nvary:\n  - {key: vehicle.mass, grid: {from: 0.5, to: 0.5, count: 1}}\n' >"$tmp/away/mine.yaml"
  (cd "$tmp/away" && "$tmp/prefix/bin/hummingbird" sweep mine.yaml --out "$tmp/out_mine" --quiet >"$tmp/out" 2>"$tmp/err") \
    && ok || fail "a sweep's scenes/hover.yaml outside the checkout: $(cat "$tmp/err")"
  expect_message "installed scene" "using the installed scene $tmp/prefix/share/hummingbird/scenes/hover.yaml"
else
  fail "cmake --install: $(cat "$tmp/install.log")"
fi
# --- --keep failures keeps the 100 failing flights of lowest index, for any --jobs; says the size first
printf 'name: many\ninitial_state: {o: [0.5, 0, 0]}\nsimulation: {duration: 0.05, dt: 0.01}\n' >"$tmp/base_many.yaml"
printf 'scene: base_many.yaml\nvary:\n  - {key: vehicle.mass, grid: {from: 0.4, to: 0.6, count: 111}}\nsuccess: {position: 0.01, angle: 0.01, by: 0.04}\n' >"$tmp/many.yaml"
for j in 1 2; do
  expect_status 0 "keep cap, jobs $j" -- "$hb" sweep "$tmp/many.yaml" --jobs $j --out "$tmp/many$j"
  expect_message "keep cap, jobs $j" "111 flights of about 6 samples; $tmp/many$j/flights/ keeps the failing flights of lowest index, at most 100 ("
  expect_message "keep cap, jobs $j" "flights/ keeps the 100 failing flights of lowest index of 111 (--keep all keeps every one)"
  [ "$(ls "$tmp/many$j/flights" | sort -n | tr '\n' ' ')" = "$(seq 0 99 | tr '\n' ' ')" ] && ok ||
    fail "keep cap, jobs $j: flights/ holds $(ls "$tmp/many$j/flights" | sort -n | tr '\n' ' ')"
done
expect_status 0 "keep all" -- "$hb" sweep "$tmp/many.yaml" --keep all --out "$tmp/manyall" --quiet
[ "$(ls "$tmp/manyall/flights" | wc -l)" -eq 111 ] && ok || fail "--keep all: not every flight kept"

# --- Relative plugin paths resolve against the file that names them, never the working folder -----
# The working folder holds a different ./mine.so (hover_feedforward) than the files' folder (pd_hover).
mkdir -p "$tmp/wd" "$tmp/files/sub"
cp "$build/plugins/hover_feedforward.so" "$tmp/wd/mine.so"
cp "$build/plugins/pd_hover.so" "$tmp/files/mine.so"
cp "$build/plugins/lqr_hover.so" "$tmp/files/sub/mine.so"
printf 'simulation: {duration: 0.5}\ncontroller: {plugin: sub/mine.so}\n' >"$tmp/files/scene.yaml"
vary='vary:\n  - {key: vehicle.mass, grid: {from: 0.45, to: 0.55, count: 2}}\n'
for spelled in ./mine.so mine.so; do
  printf "scene: scene.yaml\ncontrollers: [$spelled]\n$vary" >"$tmp/files/rel.yaml"
  expect_status 0 "sweep controllers: $spelled" -- env -C "$tmp/wd" "$hb" sweep ../files/rel.yaml --out "$tmp/out_rel" --quiet
  awk -F, 'NR>1 && $2 != "pd_hover" {exit 1}' "$tmp/out_rel/results.csv" && ok ||
    fail "controllers: [$spelled] flew another plugin: $(cat "$tmp/out_rel/results.csv")"
done
# Without controllers:, the scene's controller.plugin resolves against the scene file (sub/ in files/).
printf "scene: scene.yaml\n$vary" >"$tmp/files/rel.yaml"
expect_status 0 "sweep scene's plugin" -- env -C "$tmp/wd" "$hb" sweep ../files/rel.yaml --out "$tmp/out_rel" --quiet
awk -F, 'NR>1 && $2 != "lqr_hover" {exit 1}' "$tmp/out_rel/results.csv" && ok ||
  fail "the scene's controller.plugin flew another plugin: $(cat "$tmp/out_rel/results.csv")"
# run resolves the scene's plugin the same way; --controller (typed in the working folder) does not.
expect_status 0 "run scene's plugin" -- env -C "$tmp/wd" "$hb" run ../files/scene.yaml --out "$tmp/out_run" --no-frames --no-movie --no-plots
grep -q '"controller": "lqr_hover"' "$tmp/out_run/summary.json" && ok || fail "run: the scene's plugin path was not the scene file's"
expect_status 0 "run --controller ./mine.so" -- env -C "$tmp/wd" "$hb" run ../files/scene.yaml --controller ./mine.so --out "$tmp/out_run" --no-frames --no-movie --no-plots
grep -q '"controller": "hover_feedforward"' "$tmp/out_run/summary.json" && ok || fail "run --controller: not the working folder's"
# A missing one says where it looked.
printf "scene: scene.yaml\ncontrollers: [./gone.so]\n$vary" >"$tmp/files/rel.yaml"
expect_status 2 "sweep missing relative plugin" -- env -C "$tmp/wd" "$hb" sweep ../files/rel.yaml --out "$tmp/out_rel2" --quiet
expect_message "sweep missing relative plugin" "controllers[0]: controller plugin '../files/./gone.so': no such file"

echo "sweep_cli: $passes passed, $fails failed"
[ "$fails" -eq 0 ]
