#!/usr/bin/env bash
# Streams, exit status and signals, class by class. Invariants:
#  1. descriptors 0-2 closed at start are opened on /dev/null: no message lands in a lock file or a
#     result, and the next command into the folder works;
#  2. every command's stdout is checked: /dev/full or a full disk gives exit 1 and a message, never 0;
#  3. a stop signal inherited as ignored (nohup, env --ignore-signal) stays ignored, the others stop;
#  4. gnuplot and ffmpeg run in process groups of their own: a stop (or their own exit) ends every
#     process they started, and each is waited for (none is left, not even as a zombie);
#  5. each signal (SIGINT, SIGTERM, SIGHUP) at each stage: exit 128 + N and a message naming the
#     signal and the stage;
#  6. under mpirun, which sends every rank SIGTERM for SIGINT, SIGTERM and SIGHUP alike: the ranks
#     say so, and the interrupted result is written.
# Every wait is for a marker (a file, a row count, an open descriptor), never a fixed sleep.
# Usage: signals_test.sh BUILD_DIR SOURCE_DIR
set -u
build=$(cd "$1" && pwd); src=$(cd "$2" && pwd)
# In the sanitizer stage: every case here ends a process while its threads and children are
# mid-stage, and LeakSanitizer's exit-time scan has crashed there ("Tracer caught signal 11"),
# turning a right exit status into 1. Exit statuses are what this test checks; leaks are checked by
# every other test of that stage.
[ -n "${ASAN_OPTIONS:-}" ] && export ASAN_OPTIONS="$ASAN_OPTIONS:detect_leaks=0"
hb="$build/hummingbird"
tmp=$(mktemp -d)
cleanup() {
  mountpoint -q "$tmp/small" 2>/dev/null && umount "$tmp/small"
  # Only the processes our fakes recorded, if a failing case left any.
  [ -f "$tmp/all_pids" ] && for p in $(cat "$tmp/all_pids"); do kill -KILL "$p" 2>/dev/null; done
  rm -rf "$tmp"
}
trap cleanup EXIT
. "$src/tests/cli_lib.sh"
hover="$src/scenes/hover.yaml"
short=(--duration 0.5 --no-frames --no-movie --no-plots --quiet)
slow_create="$build/tests/faulty_plugins/slow_create.so"
mkdir -p "$tmp/bin"
# wait_for NAME SHELL-TEST: polls the test (up to 60 s); false, with a FAIL, if it never held.
wait_for() {
  for _ in $(seq 600); do eval "$2" && return 0; sleep 0.1; done
  fail "$1: timed out waiting for: $2"; return 1
}
# staged NAME FILE: FILE inside the staging folder of a command writing into $tmp/NAME.
staged() { compgen -G "$tmp/.$1.partial-*/$2" | head -1; }
rows_at_least() { local f; f=$(staged "$1" "$2"); [ -n "$f" ] && [ "$(wc -l <"$f")" -ge "$3" ]; }
# fake NAME BODY: a stand-in program on PATH ($tmp/bin). Fakes append "pid child-pid" to $HB_FAKE_PIDS.
fake() { printf '#!/usr/bin/env bash\n%s\n' "$2" >"$tmp/bin/$1"; chmod +x "$tmp/bin/$1"; }
export HB_FAKE_PIDS="$tmp/fake_pids"
# none_left NAME: every process a fake recorded is gone, not even a zombie.
none_left() {
  local left=""
  cat "$HB_FAKE_PIDS" >>"$tmp/all_pids" 2>/dev/null
  for p in $(cat "$HB_FAKE_PIDS" 2>/dev/null); do [ -e "/proc/$p" ] && left="$left $p($(awk '{print $3}' "/proc/$p/stat" 2>/dev/null))"; done
  [ -z "$left" ] && ok || fail "$1: processes left behind (pid(state)):$left"
}

printf 'simulation: {duration: 5000}\n' >"$tmp/long.yaml"
printf 'simulation: {duration: 60}\noutput: {width: 640, height: 360}\n' >"$tmp/frames.yaml"
printf 'name: two\nscene: %s\nvary:\n  - key: initial_state.theta_deg[2]\n    grid: {from: -10, to: 10, count: 2}\n' \
  "$hover" >"$tmp/two.yaml"
printf 'name: many\nscene: %s\nvary:\n  - key: initial_state.theta_deg[2]\n    grid: {from: -10, to: 10, count: 120}\n' \
  "$hover" >"$tmp/many.yaml"

# --- 1. Closed standard descriptors --------------------------------------------------------------------
# with_closed FD CMD...: CMD with descriptor FD closed; the other two into $tmp/out and $tmp/err.
with_closed() {
  local fd=$1; shift
  case $fd in
    0) "$@" <&- >"$tmp/out" 2>"$tmp/err" ;;
    1) "$@" >&- 2>"$tmp/err" ;;
    2) "$@" 2>&- >"$tmp/out" ;;
  esac
}
lock_ok() { # NAME LOCK: the lock file holds one pid and nothing else
  grep -qxE '[0-9]+' "$2" && [ "$(wc -l <"$2")" -eq 1 ] && ok || fail "$1: $2 holds: $(head -c 120 "$2" | tr '\n' '|')"
}
# An ffmpeg that refuses: the run's warning goes to stderr while its lock and results are open.
fake ffmpeg 'echo "fake ffmpeg: no encoder" >&2; exit 1'
for fd in 0 1 2; do
  d="$tmp/closed$fd"
  PATH="$tmp/bin:$PATH" with_closed $fd "$hb" run "$hover" --out "$d" --duration 0.5 --no-plots --quiet; got=$?
  [ $got -eq 0 ] && ok || fail "run, fd $fd closed: exit $got: $(cat "$tmp/err")"
  lock_ok "run, fd $fd closed" "$tmp/.closed$fd.lock"
  grep -q '"status": "completed"' "$d/summary.json" && python3 -m json.tool "$d/summary.json" >/dev/null \
    && ok || fail "run, fd $fd closed: summary.json is not a completed run's"
  whole_rows "run, fd $fd closed" "$d/state.csv"
  [ "$(ls "$d/frames" | wc -l)" -eq 16 ] && ok || fail "run, fd $fd closed: frames missing"
  # A refusal after the lock is taken (a file the run did not write): the message goes nowhere else.
  echo mine >"$d/mine.txt"
  before=$(tree_sum "$d")
  with_closed $fd "$hb" run "$hover" --out "$d" "${short[@]}"; got=$?
  [ $got -eq 2 ] && [ "$(tree_sum "$d")" = "$before" ] && ok || fail "refused run, fd $fd closed: exit $got or the folder changed"
  lock_ok "refused run, fd $fd closed" "$tmp/.closed$fd.lock"
  # The next command into the folder works.
  expect_status 0 "run after fd $fd closed" -- "$hb" run "$hover" --out "$d" "${short[@]}" --force
  [ "$(cat "$d/mine.txt")" = mine ] && ok || fail "run after fd $fd closed: the user's file changed"
  s="$tmp/closed_sweep$fd"
  with_closed $fd "$hb" sweep "$tmp/two.yaml" --out "$s" --jobs 1 --quiet; got=$?
  [ $got -eq 0 ] && ok || fail "sweep, fd $fd closed: exit $got: $(cat "$tmp/err")"
  lock_ok "sweep, fd $fd closed" "$tmp/.closed_sweep$fd.lock"
  [ "$(wc -l <"$s/results.csv")" -eq 3 ] && python3 -m json.tool "$s/sweep.json" >/dev/null && ok \
    || fail "sweep, fd $fd closed: results.csv or sweep.json is not whole"
  whole_rows "sweep, fd $fd closed" "$s/results.csv"
  expect_status 0 "sweep after fd $fd closed" -- "$hb" sweep "$tmp/two.yaml" --out "$s" --jobs 1 --quiet
  c="$tmp/closed_cmp$fd"
  with_closed $fd "$hb" compare "$hover" --out "$c" --no-plots; got=$?
  [ $got -eq 0 ] && ok || fail "compare, fd $fd closed: exit $got: $(cat "$tmp/err")"
  lock_ok "compare, fd $fd closed" "$tmp/.closed_cmp$fd.lock"
  python3 -m json.tool "$c/compare.json" >/dev/null && ok || fail "compare, fd $fd closed: compare.json is not JSON"
  expect_status 0 "compare after fd $fd closed" -- "$hb" compare "$hover" --out "$c" --no-plots
done
rm -f "$tmp/bin/ffmpeg"

# --- 2. Every write to stdout is checked -----------------------------------------------------------
full_case() { # NAME CMD...: stdout on /dev/full: exit 1 and the reason on stderr
  local name=$1; shift
  "$@" >/dev/full 2>"$tmp/err"; local got=$?
  [ $got -eq 1 ] && ok || fail "$name > /dev/full: exit $got, expected 1"
  grep -q "cannot write to standard output: No space left on device" "$tmp/err" && ok \
    || fail "$name > /dev/full: no message: $(cat "$tmp/err")"
}
full_case --version "$hb" --version
full_case --help "$hb" --help
full_case "run --help" "$hb" run --help
full_case plugins "$hb" plugins
full_case "plugins --skipped" "$hb" plugins --skipped
full_case analyze "$hb" analyze "$hover"
full_case "analyze --json" "$hb" analyze --json "$hover"
full_case run "$hb" run "$hover" --out "$tmp/full_run" "${short[@]}"
full_case sweep "$hb" sweep "$tmp/two.yaml" --out "$tmp/full_sweep" --jobs 1 --quiet
full_case compare "$hb" compare "$hover" --out "$tmp/full_cmp" --no-plots
# A refusal keeps its own status (2), and still says stdout failed when it printed there.
"$hb" run "$tmp/nope.yaml" >/dev/full 2>"$tmp/err"; got=$?
[ $got -eq 2 ] && ok || fail "bad input > /dev/full: exit $got, expected 2"
# Onto a full disk: never an empty file with exit 0.
if [ "$(id -u)" -eq 0 ] && mkdir -p "$tmp/small" && mount -t tmpfs -o size=1m tmpfs "$tmp/small" 2>/dev/null; then
  dd if=/dev/zero of="$tmp/small/filler" bs=4k 2>/dev/null
  for cmd in "analyze --json $hover" "analyze $hover" "plugins" "run $hover --out $tmp/disk_run ${short[*]}"; do
    $hb $cmd >"$tmp/small/out.txt" 2>"$tmp/err"; got=$?
    [ $got -eq 1 ] && grep -q "cannot write to standard output: No space left on device" "$tmp/err" && ok \
      || fail "full disk, $cmd: exit $got: $(cat "$tmp/err")"
  done
  umount "$tmp/small"
else
  echo "SKIPPED: full-disk stdout tests need root to mount a 1 MB tmpfs"
fi

# --- 3. A stop signal inherited as ignored stays ignored -------------------------------------------
signum() { case $1 in HUP) echo 1 ;; INT) echo 2 ;; TERM) echo 15 ;; esac; }
for sig in HUP INT TERM; do
  other=$([ $sig = TERM ] && echo INT || echo TERM)
  d="$tmp/ign$sig"
  env --default-signal=INT --ignore-signal=$sig "$hb" run "$tmp/long.yaml" --out "$d" --no-frames --no-movie \
    --no-plots --quiet >/dev/null 2>"$tmp/err_ign" &
  pid=$!
  if wait_for "ignored SIG$sig" "rows_at_least ign$sig state.csv 200"; then
    kill -$sig $pid
    n=$(wc -l <"$(staged ign$sig state.csv)")
    # Rows keep coming long after the signal (a stop would end the flight at the next sample).
    wait_for "ignored SIG$sig: flies on" "rows_at_least ign$sig state.csv $((n + 2000))" && ok
    kill -0 $pid 2>/dev/null && ok || fail "ignored SIG$sig: the run ended"
  fi
  kill -$other $pid; wait $pid; got=$?
  [ $got -eq $((128 + $(signum $other))) ] && ok || fail "ignored SIG$sig, then SIG$other: exit $got: $(cat "$tmp/err_ign")"
  grep -q "signal $(signum $other) (SIG$other)" "$tmp/err_ign" && ! grep -q "SIG$sig)" "$tmp/err_ign" && ok \
    || fail "ignored SIG$sig, then SIG$other: the message does not name SIG$other alone: $(cat "$tmp/err_ign")"
done
# nohup: SIGHUP neither ends the sweep nor changes its result; gnuplot inherits the ignore too.
fake gnuplot 'grep SigIgn /proc/self/status >"$HB_FAKE_IGN"; cat >/dev/null'
export HB_FAKE_IGN="$tmp/gnuplot_ign"
PATH="$tmp/bin:$PATH" nohup "$hb" sweep "$tmp/many.yaml" --out "$tmp/nohup" --jobs 1 --quiet >"$tmp/nohup_out" 2>"$tmp/nohup_err" &
pid=$!
if wait_for "nohup sweep" "rows_at_least nohup journal.csv 4"; then
  kill -HUP $pid; done_at_hup=$(($(wc -l <"$(staged nohup journal.csv)") - 2))
fi
wait $pid; got=$?
[ $got -eq 0 ] && ok || fail "nohup sweep after SIGHUP: exit $got: $(cat "$tmp/nohup_err")"
[ "${done_at_hup:-120}" -lt 120 ] && ok || fail "nohup sweep: SIGHUP came after the last flight"
grep -q '"status": "completed"' "$tmp/nohup/sweep.json" && [ "$(wc -l <"$tmp/nohup/results.csv")" -eq 121 ] && ok \
  || fail "nohup sweep after SIGHUP: not completed"
# SigIgn bit 0 is SIGHUP.
[ -f "$HB_FAKE_IGN" ] && [ $((0x$(awk '{print $2}' "$HB_FAKE_IGN") & 1)) -eq 1 ] && ok \
  || fail "nohup sweep: gnuplot did not inherit SIGHUP ignored: $(cat "$HB_FAKE_IGN" 2>/dev/null)"

# --- 4 and 5. Each signal at each stage; helpers and what they started end with the stop -----------
# stop_at NAME SIGNAL STAGE-REGEX MARKER-TEST CMD...: CMD in the background (SIGINT not ignored), the
# signal once the marker test holds (it may use $pid), then: exit 128 + N within 10 s, stderr names the
# signal and matches the stage, and no process a fake recorded is left. $after_kill runs after the kill.
stop_at() {
  local name=$1 sig=$2 stage=$3 marker=$4; shift 4
  : >"$HB_FAKE_PIDS"
  PATH="$tmp/bin:$PATH" env --default-signal=INT "$@" >"$tmp/stop_out" 2>"$tmp/stop_err" 7>&- &
  local pid=$!
  if ! wait_for "stop $name" "$marker"; then kill -KILL $pid; wait $pid; return; fi
  local t0; t0=$(date +%s.%N)
  kill -$sig $pid
  eval "${after_kill:-}"
  wait $pid; local got=$?
  local took; took=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }')
  local n; n=$(signum $sig)
  [ $got -eq $((128 + n)) ] && ok || fail "stop $name (SIG$sig): exit $got, expected $((128 + n)): $(cat "$tmp/stop_err")"
  awk -v t="$took" 'BEGIN { exit !(t < 10) }' && ok || fail "stop $name (SIG$sig): took $took s"
  grep -qE "interrupted by signal $n \(SIG$sig\).*($stage)" "$tmp/stop_err" && ok \
    || fail "stop $name (SIG$sig): stderr does not name the signal and /$stage/: $(cat "$tmp/stop_err")"
  none_left "stop $name (SIG$sig)"
  echo "stop $name (SIG$sig): ended $took s after the signal"
}
# A gnuplot and an ffmpeg that each start a long-lived process of their own, record both, and hang.
# The gnuplot says when its script has ended ($HB_FAKE_PIDS.fed): a sweep and a run start their
# gnuplots as the flights begin, so the pictures are being drawn only once one is fed (a run's two
# are fed at once after the 2 s they are given to answer gnuplot's `print`, which this one never does).
fake gnuplot 'sleep 300 & echo "$$ $!" >>"$HB_FAKE_PIDS"; cat >/dev/null; echo >"$HB_FAKE_PIDS.fed"; sleep 300'
# This ffmpeg takes one read of the first frame (so the run is encoding), then reads no more.
fake ffmpeg 'sleep 300 & echo "$$ $!" >>"$HB_FAKE_PIDS"; head -c 1 >/dev/null; echo >"$HB_FAKE_PIDS.read"; sleep 300'
mkfifo "$tmp/fifo"
has_fifo_open='ls -l /proc/$pid/fd 2>/dev/null | grep -q "$tmp/fifo"'
for sig in INT TERM HUP; do
  # Reading the input: the FIFO is held open by us for writing, and closed after the signal.
  exec 7<>"$tmp/fifo"
  after_kill='exec 7>&-'
  stop_at "run, reading the scene" $sig "while reading the scene" "$has_fifo_open" "$hb" run "$tmp/fifo" --out "$tmp/s_read" "${short[@]}"
  exec 7<>"$tmp/fifo"
  stop_at "analyze, reading the scene" $sig "while reading the scene" "$has_fifo_open" "$hb" analyze "$tmp/fifo"
  exec 7<>"$tmp/fifo"
  stop_at "sweep, reading the sweep file" $sig "while reading the sweep file" "$has_fifo_open" "$hb" sweep "$tmp/fifo" --out "$tmp/s_sread" --quiet
  exec 7<>"$tmp/fifo"
  stop_at "compare, reading the scene" $sig "while reading the scene" "$has_fifo_open" "$hb" compare "$tmp/fifo" --out "$tmp/s_cread"
  after_kill=""
  [ ! -e "$tmp/s_read" ] && [ ! -e "$tmp/s_sread" ] && [ ! -e "$tmp/s_cread" ] && ok || fail "a stop while reading left an output folder"
  # Inside a plugin's create() (it records its pid first).
  export HB_TEST_MARKER="$tmp/created"
  rm -f "$HB_TEST_MARKER"
  stop_at "run, create()" $sig "create\(\)" '[ -s "$HB_TEST_MARKER" ]' "$hb" run "$hover" --controller "$slow_create" --out "$tmp/s_create" "${short[@]}"
  printf 'name: slow\nscene: %s\ncontrollers: [%s]\nvary:\n  - key: vehicle.mass\n    grid: {from: 0.5, to: 0.6, count: 2}\n' \
    "$hover" "$slow_create" >"$tmp/slow_sweep.yaml"
  rm -f "$HB_TEST_MARKER"
  stop_at "sweep, create()" $sig "create\(\)" '[ -s "$HB_TEST_MARKER" ]' "$hb" sweep "$tmp/slow_sweep.yaml" --out "$tmp/s_screate" --quiet
  unset HB_TEST_MARKER
  [ ! -e "$tmp/s_create" ] && [ ! -e "$tmp/s_screate" ] && ok || fail "a stop in create() left an output folder"
  # The flight, rendering, encoding, plotting.
  stop_at "run, flight" $sig "during the flight|inside the integrator step" "rows_at_least s_flight$sig state.csv 100" \
    "$hb" run "$tmp/long.yaml" --out "$tmp/s_flight$sig" --no-frames --no-movie --no-plots --quiet
  stop_at "run, rendering" $sig "while rendering frames" "[ -n \"\$(staged s_render$sig frames/frame_00005.png)\" ]" \
    "$hb" run "$tmp/frames.yaml" --out "$tmp/s_render$sig" --no-movie --no-plots --quiet
  stop_at "run, encoding" $sig "while encoding frames" '[ -e "$HB_FAKE_PIDS.read" ]' \
    "$hb" run "$tmp/frames.yaml" --out "$tmp/s_encode$sig" --no-plots --quiet
  rm -f "$HB_FAKE_PIDS.read" "$HB_FAKE_PIDS.fed"
  stop_at "run, plotting" $sig "while plotting" '[ -e "$HB_FAKE_PIDS.fed" ]' \
    "$hb" run "$hover" --out "$tmp/s_plot$sig" --duration 1 --no-frames --no-movie --quiet
  for d in flight render encode plot; do
    grep -q '"status": "interrupted"' "$tmp/s_$d$sig/summary.json" && ok || fail "stop $d (SIG$sig): summary.json not interrupted"
  done
  stop_at "sweep, flights" $sig "after [0-9]+ of 120 flights" "rows_at_least s_sweep$sig journal.csv 4" \
    "$hb" sweep "$tmp/many.yaml" --out "$tmp/s_sweep$sig" --jobs 1 --quiet
  grep -q '"status": "interrupted"' "$tmp/s_sweep$sig/sweep.json" && ok || fail "stop sweep (SIG$sig): sweep.json not interrupted"
  rm -f "$HB_FAKE_PIDS.fed"
  stop_at "sweep, plotting" $sig "while plotting" '[ -e "$HB_FAKE_PIDS.fed" ]' \
    "$hb" sweep "$tmp/two.yaml" --out "$tmp/s_splot$sig" --jobs 1 --quiet
  stop_at "compare, plotting" $sig "while plotting" '[ -s "$HB_FAKE_PIDS" ]' \
    "$hb" compare "$hover" --out "$tmp/s_cplot$sig"
done
# A gnuplot that exits at once and leaves a process running: the run completes, the process is ended.
fake gnuplot 'sleep 300 & echo "$$ $!" >>"$HB_FAKE_PIDS"; cat >/dev/null; exit 0'
: >"$HB_FAKE_PIDS"
PATH="$tmp/bin:$PATH" "$hb" run "$hover" --out "$tmp/leaver" --duration 1 --no-frames --no-movie --quiet >/dev/null 2>&1
[ -s "$HB_FAKE_PIDS" ] && ok || fail "the fake gnuplot did not run"
none_left "a gnuplot that left a process running"
rm -f "$tmp/bin/gnuplot" "$tmp/bin/ffmpeg"

# --- 6. Under mpirun ---------------------------------------------------------------------------------
# Open MPI's mpirun sends SIGCONT and SIGTERM to every rank when it gets SIGINT, SIGTERM or SIGHUP (it
# cannot forward SIGINT), then SIGKILL; and it exits 1 itself. The ranks say the SIGTERM came from it.
if command -v mpirun >/dev/null && "$hb" --version | grep -q "MPI"; then
  printf 'controller: {time_limit: 600}\nsimulation: {duration: 1}\n' >"$tmp/slow_base.yaml"
  printf 'name: slow\nscene: slow_base.yaml\ncontrollers: [%s]\nvary:\n  - key: vehicle.mass\n    grid: {from: 0.5, to: 0.6, count: 2}\n' \
    "$slow_create" >"$tmp/slow_sweep_600.yaml"
  mpi=(mpirun --oversubscribe -n 2)
  [ "$(id -u)" -eq 0 ] && mpi=(mpirun --allow-run-as-root --oversubscribe -n 2)
  for sig in INT TERM HUP; do
    mpi_stop() { # NAME STAGE-REGEX MARKER CMD...
      local name=$1 stage=$2 marker=$3; shift 3
      env --default-signal=INT "${mpi[@]}" "$@" >"$tmp/mpi_out" 2>"$tmp/mpi_err" &
      local pid=$!
      if ! wait_for "mpirun $name" "$marker"; then kill -KILL $pid; wait $pid; return; fi
      kill -$sig $pid; wait $pid; local got=$?
      [ $got -eq 1 ] && ok || fail "mpirun $name, SIG$sig: mpirun's exit $got, expected Open MPI's 1"
      grep -qE "interrupted by signal 15 \(SIGTERM from mpirun: it sends SIGTERM to every rank for SIGINT or Ctrl-C, SIGTERM and SIGHUP alike\).*($stage)" "$tmp/mpi_err" && ok \
        || fail "mpirun $name, SIG$sig: the message does not say mpirun's SIGTERM and /$stage/: $(cat "$tmp/mpi_err")"
      grep -q "SIGINT)\|SIGHUP)" "$tmp/mpi_err" && fail "mpirun $name, SIG$sig: names a signal the ranks never got" || ok
    }
    mpi_stop "sweep, flights" "after [0-9]+ of 120 flights" "rows_at_least m_sweep$sig journal.csv 4" \
      "$hb" sweep "$tmp/many.yaml" --out "$tmp/m_sweep$sig" --jobs 1 --quiet
    grep -q '"status": "interrupted"' "$tmp/m_sweep$sig/sweep.json" && ok || fail "mpirun SIG$sig: sweep.json not interrupted"
    whole_rows "mpirun SIG$sig" "$tmp/m_sweep$sig/results.csv"
    export HB_TEST_MARKER="$tmp/mcreated"
    rm -f "$HB_TEST_MARKER"
    # (A time limit far beyond the start of two ranks on a loaded machine.)
    mpi_stop "sweep, create()" "create\(\)" '[ "$(wc -l 2>/dev/null <"$HB_TEST_MARKER")" = 2 ]' \
      "$hb" sweep "$tmp/slow_sweep_600.yaml" --out "$tmp/m_create$sig" --quiet
    unset HB_TEST_MARKER
    [ ! -e "$tmp/m_create$sig" ] && ok || fail "mpirun SIG$sig in create(): left an output folder"
  done
else
  echo "SKIPPED: mpirun stops (no mpirun on PATH, or hummingbird built without MPI)"
fi

echo "signals: $passes passed, $fails failed"
[ "$fails" -eq 0 ]
