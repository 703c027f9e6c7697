#!/usr/bin/env bash
# A plugin that ends the process, and a sweep that never loses a finished flight:
# - `run` with a plugin that calls exit(0)/exit(3)/quick_exit, abort()s, segfaults (a write through
#   NULL, raise(SIGSEGV)), divides by zero or overflows its stack: exit 1 (never 0), a message naming
#   the controller, the call and t, summary.json with status controller_error; in create(): exit 1;
#   SIGKILL or _exit(0), which no handler sees: the watching parent writes the summary, exit 1;
# - a sweep in which some flights' plugin ends the process (segv, abort, exit(0), SIGKILL, _exit(0);
#   each with --jobs 1 or 2): one command ends with every row (those flights controller_error, the
#   others flown), exit 1, results.csv byte-identical across jobs and crash kinds, nothing left over;
# - a full disk at the end (results.csv, a map PNG; tests/faulty_plugins/enospc_shim.c): the journal
#   and staging folder are kept, the message says so, and --resume finishes with resumed = the
#   journal's rows and a results.csv equal to an undisturbed run's;
# - journal rows are validated; a staging folder whose PID is alive but belongs to another process
#   (PID reuse) is seen as dead; a dead rank's scratch folder is removed; --resume --keep all makes a
#   removed flights/<i>/ again.
# Usage: crash_test.sh BUILD_DIR SOURCE_DIR
set -u
build=$1; src=$2
hb="$build/hummingbird"
crash="$build/tests/faulty_plugins/crash.so"
shim="$(cd "$build" && pwd)/tests/faulty_plugins/enospc_shim.so"  # Absolute: gnuplot runs elsewhere.
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$src/tests/cli_lib.sh"
json() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$@"; }

scene() {  # scene FILE MODE [EXTRA CONFIG]: a 0.6 s hover whose controller crashes at t = 0.3 s.
  cat >"$1" <<YAML
name: crashy
initial_state: {o: [0, 0, 0]}
simulation: {duration: 0.6, dt: 0.01}
controller: {plugin: $crash, config: {mode: $2, at: 0.3${3:-}}}
YAML
}

# --- run: every catchable way of ending the process --------------------------------------------
for mode in exit0 exit3 quick_exit abort segv raise_segv fpe stack; do
  scene "$tmp/s.yaml" $mode
  expect_status 1 "run $mode" -- "$hb" run "$tmp/s.yaml" --out "$tmp/run-$mode" --no-frames --no-movie --no-plots
  expect_message "run $mode" "controller 'crash' ended the process in update() at t = 0.3 s"
  [ "$(json "$tmp/run-$mode/summary.json" 'd["status"]')" = controller_error ] && ok ||
    fail "run $mode: summary.json status is not controller_error"
  json "$tmp/run-$mode/summary.json" 'd["message"]' | grep -q "ended the process in update() at t = 0.3 s" && ok ||
    fail "run $mode: summary.json message"
  [ "$(($(wc -l <"$tmp/run-$mode/state.csv") - 1))" -eq 30 ] && ok || fail "run $mode: state.csv should hold t = 0 .. 0.29"
done
scene "$tmp/s.yaml" segv
"$hb" run "$tmp/s.yaml" --out "$tmp/run-sig" --no-frames --no-movie --no-plots 2>"$tmp/err" >/dev/null
expect_message "run segv" "(signal 11, SIGSEGV)"
scene "$tmp/s.yaml" exit0
"$hb" run "$tmp/s.yaml" --out "$tmp/run-ex" --no-frames --no-movie --no-plots 2>"$tmp/err" >/dev/null
expect_message "run exit0" "(it called exit with status 0)"
# In create(): nothing was started, nothing is written; never exit 0.
scene "$tmp/s.yaml" exit0 ', in: create'
expect_status 1 "run create exit0" -- "$hb" run "$tmp/s.yaml" --out "$tmp/run-create" --no-frames --no-movie
expect_message "run create exit0" "controller 'crash' ended the process in create()"
expect_no_result "run create exit0" "$tmp/run-create"
scene "$tmp/s.yaml" abort ', in: reset'
expect_status 1 "run reset abort" -- "$hb" run "$tmp/s.yaml" --out "$tmp/run-reset" --no-frames --no-movie --no-plots
expect_message "run reset abort" "ended the process in reset() (signal 6, SIGABRT)"
# SIGKILL and _exit() cannot be caught in the process: the watching parent still reports them.
for mode in kill _exit0; do
  scene "$tmp/s.yaml" $mode
  expect_status 1 "run $mode" -- "$hb" run "$tmp/s.yaml" --out "$tmp/run-$mode" --no-frames --no-movie --no-plots
  expect_message "run $mode" "controller 'crash' ended the process during the flight"
  [ "$(json "$tmp/run-$mode/summary.json" 'd["status"]')" = controller_error ] && ok ||
    fail "run $mode: summary.json status is not controller_error"
  [ "$(($(wc -l <"$tmp/run-$mode/state.csv") - 1))" -eq 30 ] && ok || fail "run $mode: state.csv should hold t = 0 .. 0.29"
done
expect_message "run _exit0" "(exit status 0 before it finished"

# --- sweep: some flights crash, all others are flown, in one command --------------------------
# 3 x 3: the last axis (mass) varies fastest; mass 0.6 > 0.55 crashes: flights 2, 5, 8.
sweep_files() {  # sweep_files MODE
  scene "$tmp/base.yaml" "$1" ', mass_above: 0.55'
  cat >"$tmp/sw.yaml" <<'YAML'
name: sw
scene: base.yaml
vary:
  - key: initial_state.o[0]
    grid: {from: 0, to: 0.1, count: 3}
  - {key: vehicle.mass, grid: {from: 0.4, to: 0.6, count: 3}}
YAML
}
ref=""
for case in segv:1 segv:2 abort:2 exit0:1 kill:2 _exit0:1; do
  mode=${case%:*} jobs=${case#*:}
  {
    sweep_files $mode
    name="sweep $mode jobs $jobs"
    out="$tmp/sw-$mode-$jobs"
    expect_status 1 "$name" -- "$hb" sweep "$tmp/sw.yaml" --jobs $jobs --out "$out" --quiet
    expect_message "$name" "flight 2: controller 'crash' ended the process"
    [ "$(($(wc -l <"$out/results.csv") - 1))" -eq 9 ] && ok || fail "$name: expected 9 rows: $(cat "$tmp/err")"
    crashed=$(awk -F, 'NR>1 && $5 == "controller_error" {print $1}' "$out/results.csv" | tr '\n' ' ')
    [ "$crashed" = "2 5 8 " ] && ok || fail "$name: controller_error rows are '$crashed', expected '2 5 8 '"
    [ "$(awk -F, 'NR>1 && $5 == "completed"' "$out/results.csv" | wc -l)" -eq 6 ] && ok ||
      fail "$name: the 6 other flights are not all completed"
    [ -z "$(ls -a "$tmp" | grep "^\.sw-$mode-$jobs\.partial-")" ] && [ ! -e "$out/journal.csv" ] && ok ||
      fail "$name: a staging folder or the journal was left"
    [ "$(json "$out/sweep.json" 'd["counts"]["controller_error"]')" = 3 ] && ok || fail "$name: sweep.json counts"
    if [ -z "$ref" ]; then ref="$out/results.csv"; else
      cmp -s "$ref" "$out/results.csv" && ok || fail "$name: results.csv differs from the segv --jobs 1 one"; fi
  }
done
# A resume of a finished sweep flies nothing and keeps every row.
expect_status 0 "resume finished" -- "$hb" sweep "$tmp/sw.yaml" --out "$tmp/sw-_exit0-1" --quiet --resume
[ "$(json "$tmp/sw-_exit0-1/sweep.json" 'd["resumed"], d["flown"]')" = "(9, 0)" ] && ok || fail "resume finished: resumed"

# --- A full disk at the end keeps the journal; --resume finishes from it ----------------------
cat >"$tmp/base.yaml" <<'YAML'
name: base
initial_state: {o: [0.2, 0, 0], theta: [0, 0, 0]}
simulation: {duration: 1, dt: 0.01}
YAML
cat >"$tmp/grid.yaml" <<'YAML'
name: grid
scene: base.yaml
vary:
  - key: initial_state.theta_deg[2]
    grid: {from: -60, to: 60, count: 3}
  - key: initial_state.theta_deg[1]
    grid: {from: -60, to: 60, count: 3}
success: {position: 0.05, angle: 0.05, by: 0.8}
YAML
expect_status 0 "reference" -- "$hb" sweep "$tmp/grid.yaml" --jobs 2 --out "$tmp/ref" --quiet --keep all
for what in results.csv .png; do
  out="$tmp/full-${what#.}"
  name="full disk at $what"
  expect_status 1 "$name" -- env HB_TEST_ENOSPC="$what" LD_PRELOAD="$shim" \
    "$hb" sweep "$tmp/grid.yaml" --jobs 2 --out "$out" --quiet --keep all
  expect_message "$name" "No space left on device"
  expect_message "$name" "journaled so far are kept in"
  [ ! -e "$out" ] && ok || fail "$name: the output folder was put in place"
  journal=$(ls "$tmp"/.full-${what#.}.partial-*/journal.csv 2>/dev/null | head -1)
  [ -n "$journal" ] && [ "$(($(wc -l <"$journal") - 2))" -eq 9 ] && ok || fail "$name: the journal was not kept whole"
  expect_status 0 "$name: resume" -- "$hb" sweep "$tmp/grid.yaml" --jobs 2 --out "$out" --quiet --keep all --resume
  [ "$(json "$out/sweep.json" 'd["resumed"], d["flown"]')" = "(9, 0)" ] && ok ||
    fail "$name: resume: resumed, flown = $(json "$out/sweep.json" 'd["resumed"], d["flown"]'), expected 9, 0"
  cmp -s "$tmp/ref/results.csv" "$out/results.csv" && ok || fail "$name: resumed results.csv differs"
  [ "$(ls "$out/flights" | wc -l)" -eq 9 ] && ok || fail "$name: flights/ lost"
  [ -z "$(ls -a "$tmp" | grep "^\.full-${what#.}\.partial-")" ] && ok || fail "$name: the kept staging folder stayed"
  [ -e "$out/plots" ] && ok || fail "$name: resume drew no maps"
done

# --- Journal rows are validated; a dead run is recognised by more than its PID ------------------
# A dead run's staging folder beside output "val": named with the PID of this (live) shell, as after
# PID reuse, its marker naming another start time. Its journal: the reference rows, then forged ones.
fp=$(json "$tmp/ref/sweep.json" 'd["fingerprint"]')
boot=$(cat /proc/sys/kernel/random/boot_id)
stale="$tmp/.val.partial-$$-abcdef"
mkdir -p "$stale"
echo "$$ 1 $boot" >"$stale/.hummingbird-partial"
{
  echo "# $fp"; head -1 "$tmp/ref/results.csv"
  sed -n '2,5p' "$tmp/ref/results.csv"                               # flights 0..3: valid
  sed -n '7p' "$tmp/ref/results.csv" | sed 's/^5,/19,/'              # index out of range
  sed -n '7p' "$tmp/ref/results.csv" | sed 's/,completed,/,bogus\x01,/'   # status not ours, control char
  sed -n '7p' "$tmp/ref/results.csv" | sed 's/,completed,/,bogus,/'  # status not ours
  sed -n '8p' "$tmp/ref/results.csv" | sed 's/^6,[^,]*,/6,lqr_other,/'  # another controller's name
  sed -n '9p' "$tmp/ref/results.csv" | awk -F, -v OFS=, '{$3 = "-59"; print}'  # not this flight's value
  sed -n '10p' "$tmp/ref/results.csv" | awk -F, -v OFS=, '{$8 = "12x"; print}'  # not a number
  sed -n '10p' "$tmp/ref/results.csv" | sed 's/$/,1/'                # a column too many
  sed -n '9p' "$tmp/ref/results.csv" | awk -F, -v OFS=, '{$6 = "2"; print}'  # success neither 0 nor 1
} >"$stale/journal.csv"
expect_status 0 "validated journal" -- "$hb" sweep "$tmp/grid.yaml" --jobs 2 --out "$tmp/val" --quiet --resume --keep none
expect_message "validated journal" "8 rows of the previous results or journals are not rows this sweep writes"
[ "$(json "$tmp/val/sweep.json" 'd["resumed"], d["flown"]')" = "(4, 5)" ] && ok ||
  fail "validated journal: resumed, flown = $(json "$tmp/val/sweep.json" 'd["resumed"], d["flown"]'), expected 4, 5"
cmp -s "$tmp/ref/results.csv" "$tmp/val/results.csv" && ok || fail "validated journal: results.csv differs"
[ ! -e "$stale" ] && ok || fail "validated journal: the dead run's staging folder (PID reused) was not removed"
# A staging folder of a live process (this shell, with its true start time) is left alone.
live="$tmp/.val.partial-$$-ghijkl"
mkdir -p "$live"
echo "$$ $(awk '{sub(/.*\) /, ""); print $20}' /proc/$$/stat) $boot" >"$live/.hummingbird-partial"
expect_status 0 "live staging" -- "$hb" sweep "$tmp/grid.yaml" --out "$tmp/val" --quiet --keep none
[ -d "$live" ] && ok || fail "live staging: a live process's staging folder was removed"
rm -rf "$live"

# --- Scratch folders of dead ranks are removed by whoever finds them ---------------------------
mkdir -p "$tmp/scratch/hummingbird-rank-dead01" "$tmp/scratch/hummingbird-rank-live01"
echo "$$ 1 $boot" >"$tmp/scratch/hummingbird-rank-dead01/.hummingbird-partial"
echo "$$ $(awk '{sub(/.*\) /, ""); print $20}' /proc/$$/stat) $boot" >"$tmp/scratch/hummingbird-rank-live01/.hummingbird-partial"
expect_status 0 "scratch" -- env TMPDIR="$tmp/scratch" "$hb" sweep "$tmp/grid.yaml" --out "$tmp/val" --quiet --keep none
[ ! -e "$tmp/scratch/hummingbird-rank-dead01" ] && ok || fail "scratch: a dead rank's scratch folder was kept"
[ -d "$tmp/scratch/hummingbird-rank-live01" ] && ok || fail "scratch: a live rank's scratch folder was removed"

# --- --resume --keep all makes a removed flights/<i>/ again ------------------------------------
cp -a "$tmp/ref" "$tmp/keep"
rm -rf "$tmp/keep/flights/3"
expect_status 0 "keep all" -- "$hb" sweep "$tmp/grid.yaml" --out "$tmp/keep" --quiet --resume --keep all
[ -s "$tmp/keep/flights/3/state.csv" ] && [ -s "$tmp/keep/flights/3/summary.json" ] && ok ||
  fail "keep all: flights/3 was not made again"
cmp -s "$tmp/ref/flights/3/state.csv" "$tmp/keep/flights/3/state.csv" && ok || fail "keep all: flights/3 differs"
[ "$(json "$tmp/keep/sweep.json" 'd["resumed"], d["flown"]')" = "(8, 1)" ] && ok || fail "keep all: resumed, flown"
cmp -s "$tmp/ref/results.csv" "$tmp/keep/results.csv" && ok || fail "keep all: results.csv differs"

echo "crash: $passes passed, $fails failed"
[ "$fails" -eq 0 ]
