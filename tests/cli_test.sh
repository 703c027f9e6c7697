#!/usr/bin/env bash
# The `hummingbird` command end to end: runs complete and their CSV is well formed, controllers swap
# without recompiling, and every kind of bad input exits 2 with a message and leaves no result.
# Usage: cli_test.sh BUILD_DIR SOURCE_DIR
set -u
build=$1; src=$2
hb="$build/hummingbird"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
. "$src/tests/cli_lib.sh"

# --- Runs complete, CSV well formed -------------------------------------------------------------
for c in hover_feedforward pd_hover lqr_hover; do
  expect_status 0 "run $c" -- "$hb" run "$src/scenes/hover.yaml" --controller "$c" --out "$tmp/$c" --no-frames --no-movie --no-plots
  csv="$tmp/$c/state.csv"
  head -1 "$csv" | grep -q '^t,o1,o2,o3,theta1,theta2,theta3,v1,v2,v3,w1,w2,w3,u1,u2,u3,u4,sigma1,sigma2,sigma3,sigma4' \
    && ok || fail "$c: header"
  # 1001 rows after the header, every row with as many fields as the header, t = i * 0.01.
  awk -F, 'NR==1{n=NF; next} NF!=n{print "row " NR " has " NF " fields"; exit 1}
           { if (($1 - (NR-2)*0.01)^2 > 1e-20) { print "row " NR " t=" $1; exit 1 } }
           END { if (NR != 1002) { print NR-1 " rows"; exit 1 } }' "$csv" && ok || fail "$c: CSV shape"
  grep -q '"status": "completed"' "$tmp/$c/summary.json" && ok || fail "$c: summary status"
  grep -q "\"controller\": \"$c\"" "$tmp/$c/summary.json" && ok || fail "$c: summary controller"
done
# Swapping the controller changes the flight.
if cmp -s "$tmp/hover_feedforward/state.csv" "$tmp/pd_hover/state.csv"; then fail "trajectories identical"; else ok; fi
# The open-loop baseline falls away from the start; pd_hover holds altitude (o3 ends near 0).
awk -F, 'END{ if ($4 < 5) exit 1 }' "$tmp/hover_feedforward/state.csv" && ok || fail "feedforward should drift down"
awk -F, 'END{ if ($4 > 0.01 || $4 < -0.01) exit 1 }' "$tmp/pd_hover/state.csv" && ok || fail "pd_hover altitude"
# The LQR (default) ends at the origin, level.
awk -F, 'END{ for (i=2;i<=7;i++) if ($i > 1e-3 || $i < -1e-3) exit 1 }' "$tmp/lqr_hover/state.csv" && ok || fail "lqr_hover final state"
# A plugin given by path works as by name.
expect_status 0 "plugin by path" -- "$hb" run "$src/scenes/hover.yaml" --controller "$build/plugins/pd_hover.so" --out "$tmp/bypath" --no-frames --no-movie --no-plots
cmp -s "$tmp/bypath/state.csv" "$tmp/pd_hover/state.csv" && ok || fail "plugin by path differs from by name"
# Rendering peeks at copies of the state: the flight (state.csv) is the same with or without frames.
expect_status 0 "run with frames" -- "$hb" run "$src/scenes/hover.yaml" --duration 2 --out "$tmp/withframes" --no-movie --no-plots --quiet
expect_status 0 "run without frames" -- "$hb" run "$src/scenes/hover.yaml" --duration 2 --out "$tmp/noframes" --no-frames --no-movie --no-plots
cmp -s "$tmp/withframes/state.csv" "$tmp/noframes/state.csv" && ok || fail "state.csv differs when frames are rendered"
[ "$(ls "$tmp/withframes/frames" | wc -l)" -eq 61 ] && ok || fail "61 frames for 2 s at 30 fps"

# --- The target: reached or not, and a ground to crash into -----------------------------------------
# json_number FILE KEY: the number (or null) after "KEY": in FILE.
json_number() { grep -o "\"$2\": [^,]*" "$1" | head -1 | sed 's/.*: //'; }
# The homework flight reaches the target: run says when, as summary.json's target.settle_time does.
expect_status 0 "hover reaches" -- "$hb" run "$src/scenes/hover.yaml" --out "$tmp/reach" --no-frames --no-movie --no-plots
grep -qE '^hover: completed with lqr_hover, reached the target at t = [0-9.]+ s; 1001 samples' "$tmp/out" \
  && ok || fail "hover: terminal line: $(cat "$tmp/out")"
line_t=$(sed -n 's/.*reached the target at t = \([0-9.]*\) s.*/\1/p' "$tmp/out")
[ "$(json_number "$tmp/reach/summary.json" reached)" = true ] && ok || fail "hover: target.reached"
[ "$(json_number "$tmp/reach/summary.json" settle_time)" = "$line_t" ] && ok \
  || fail "hover: settle_time $(json_number "$tmp/reach/summary.json" settle_time) vs the line's $line_t"
grep -q settle_time_1cm "$tmp/reach/summary.json" && fail "summary.json still has settle_time_1cm" || ok
# The issue's Q, R: the vehicle falls about 430 m spinning; it completes but never reaches the target
# (the old settle_time_1cm said it settled at its last sample). Not reaching it is exit 0.
sed 's/^  config: {}/  config: {Q: [100,100,100,10,10,10,1,1,1,.1,.1,.1], R: [10,10,10,1]}/' "$src/scenes/hover.yaml" >"$tmp/fall.yaml"
expect_status 0 "a fall is not an error" -- "$hb" run "$tmp/fall.yaml" --out "$tmp/fall" --no-frames --no-movie --no-plots
grep -qE '^hover: completed with lqr_hover, did not reach the target \(final distance 4[0-9][0-9](\.[0-9])? m\)' "$tmp/out" \
  && ok || fail "fall: terminal line: $(cat "$tmp/out")"
[ "$(json_number "$tmp/fall/summary.json" reached)" = false ] && ok || fail "fall: target.reached"
[ "$(json_number "$tmp/fall/summary.json" settle_time)" = null ] && ok || fail "fall: target.settle_time not null"
awk -v d="$(json_number "$tmp/fall/summary.json" final_position_error)" 'BEGIN { exit !(d > 400 && d < 500) }' \
  && ok || fail "fall: final_position_error"
# With a ground 2 m below the start the same flight crashes: status crashed, time and impact speed, exit 1.
{ cat "$tmp/fall.yaml"; echo "ground: {height: 1.5}"; } >"$tmp/ground.yaml"
expect_status 1 "ground crash" -- "$hb" run "$tmp/ground.yaml" --out "$tmp/crash" --no-frames --no-movie --no-plots
grep -qE 'hummingbird run: crashed at t = [0-9.]+ s: the (hub centre|centre of rotor [1-4]) is [0-9.e-]+ m below the ground \(ground.height = 1.5 m, z down\), impact speed [0-9.]+ m/s' "$tmp/err" \
  && ok || fail "ground crash: message: $(cat "$tmp/err")"
grep -q '"status": "crashed"' "$tmp/crash/summary.json" && ok || fail "ground crash: summary status"
grep -qE '^hover: crashed with lqr_hover, did not reach the target' "$tmp/out" && ok || fail "ground crash: line: $(cat "$tmp/out")"
# state.csv stops at the last sample above the ground: the crash time is one period after it.
crash_t=$(sed -n 's/.*crashed at t = \([0-9.]*\) s.*/\1/p' "$tmp/err")
awk -F, -v t="$crash_t" 'END { exit !(($1 - (t - 0.01))^2 < 1e-12 && $4 <= 1.5) }' "$tmp/crash/state.csv" \
  && ok || fail "ground crash: last row $(tail -1 "$tmp/crash/state.csv" | cut -d, -f1-4), crash at $crash_t"
# The ground off (the default) is the homework's flight, bit for bit; a bad ground is bad input.
printf 'ground: {height: 1.5, hieght: 2}\n' >"$tmp/badground.yaml"
expect_status 2 "ground: unknown key" -- "$hb" run "$tmp/badground.yaml" --out "$tmp/bad_ground"
expect_message "ground: unknown key" "badground.yaml:1:23: ground.hieght: unknown key 'hieght' (did you mean 'height'?)"
expect_no_result "ground: unknown key" "$tmp/bad_ground"
printf 'ground:\n  height: .nan\n' >"$tmp/nanground.yaml"
expect_status 2 "ground: nan" -- "$hb" run "$tmp/nanground.yaml" --out "$tmp/nan_ground"
expect_message "ground: nan" "nanground.yaml:2:11: ground.height: expected a finite number, got '.nan'"

# $HUMMINGBIRD_PLUGIN_PATH is searched for plugins given by name.
mkdir -p "$tmp/myplugins" && cp "$build/plugins/pd_hover.so" "$tmp/myplugins/my_pd.so"
HUMMINGBIRD_PLUGIN_PATH="$tmp/nothing:$tmp/myplugins" expect_status 0 "plugin path env" -- \
  "$hb" run "$src/scenes/hover.yaml" --controller my_pd --duration 1 --out "$tmp/envplugin" --no-frames --no-movie --no-plots
HUMMINGBIRD_PLUGIN_PATH="$tmp/myplugins" "$hb" plugins | grep -q "^pd_hover .*$tmp/myplugins/my_pd.so" && ok || fail "plugins lists the env path"
# `plugins` lists the three shipped ones with where they were found.
"$hb" plugins >"$tmp/plugins" 2>&1
for c in hover_feedforward pd_hover lqr_hover; do grep -q "^$c .*$c.so" "$tmp/plugins" && ok || fail "plugins lists $c"; done

# --- Bad input: exit 2, a clear message, no result -----------------------------------------------
expect_status 2 "missing scene" -- "$hb" run "$tmp/nope.yaml" --out "$tmp/bad1"
expect_message "missing scene" "nope.yaml: cannot open the scene file"
expect_no_result "missing scene" "$tmp/bad1"

printf 'vehicle:\n  mass: 0.5\n  kf: 1e-5\n' >"$tmp/typo.yaml"
expect_status 2 "unknown key" -- "$hb" run "$tmp/typo.yaml" --out "$tmp/bad2"
expect_message "unknown key" "typo.yaml:3:3: vehicle.kf: unknown key 'kf' (did you mean 'kF'?)"
expect_no_result "unknown key" "$tmp/bad2"

printf 'controller: {plugin: no_such_controller}\n' >"$tmp/noplugin.yaml"
expect_status 2 "unknown plugin" -- "$hb" run "$tmp/noplugin.yaml" --out "$tmp/bad3"
expect_message "unknown plugin" "controller plugin 'no_such_controller' not found"
expect_no_result "unknown plugin" "$tmp/bad3"

expect_status 2 "plugin path missing" -- "$hb" run "$src/scenes/hover.yaml" --controller "$tmp/nowhere/my.so" --out "$tmp/bad3b"
expect_message "plugin path missing" "controller plugin '$tmp/nowhere/my.so': no such file"
expect_no_result "plugin path missing" "$tmp/bad3b"

expect_status 2 "not a plugin" -- "$hb" run "$src/scenes/hover.yaml" --controller "$src/tests/faulty_plugins/not_a_plugin.so" --out "$tmp/bad4"
expect_message "not a plugin" "cannot be loaded"
expect_no_result "not a plugin" "$tmp/bad4"

expect_status 2 "ABI mismatch" -- "$hb" run "$src/scenes/hover.yaml" --controller "$build/tests/faulty_plugins/abi_mismatch.so" --out "$tmp/bad5"
expect_message "ABI mismatch" "built for controller ABI version 3, this simulator speaks versions 1 and 2"
expect_no_result "ABI mismatch" "$tmp/bad5"

expect_status 2 "no entry point" -- "$hb" run "$src/scenes/hover.yaml" --controller "$build/tests/faulty_plugins/no_entry.so" --out "$tmp/bad6"
expect_message "no entry point" "has no entry point 'hummingbird_controller'"

printf 'controller:\n  plugin: lqr_hover\n  config: {Q: [1, 2, 3]}\n' >"$tmp/badq.yaml"
expect_status 2 "plugin rejects config" -- "$hb" run "$tmp/badq.yaml" --out "$tmp/bad7"
expect_message "plugin rejects config" "rejected its config: config key 'Q' must be a list of 12 finite numbers"
expect_no_result "plugin rejects config" "$tmp/bad7"

printf 'controller:\n  plugin: lqr_hover\n  config: {Q: [1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, -1]}\n' >"$tmp/negq.yaml"
expect_status 2 "LQR Q indefinite" -- "$hb" run "$tmp/negq.yaml" --out "$tmp/bad7b"
expect_message "LQR Q indefinite" "Qd must be positive semidefinite"
printf 'controller:\n  plugin: lqr_hover\n  config: {R: [1, 1, 1, 0]}\n' >"$tmp/zeror.yaml"
expect_status 2 "LQR R singular" -- "$hb" run "$tmp/zeror.yaml" --out "$tmp/bad7c"
expect_message "LQR R singular" "Rd must be positive definite"
expect_no_result "LQR R singular" "$tmp/bad7c"

printf 'controller:\n  plugin: pd_hover\n  config: {kp: 3}\n' >"$tmp/badkey.yaml"
expect_status 2 "plugin unknown config key" -- "$hb" run "$tmp/badkey.yaml" --out "$tmp/bad8"
expect_message "plugin unknown config key" "unknown config key 'kp'"

expect_status 2 "create fails" -- "$hb" run "$src/scenes/hover.yaml" --controller "$build/tests/faulty_plugins/create_fails.so" --out "$tmp/bad9"
expect_message "create fails" "gain 'k' must be positive, got -3"

expect_status 2 "bad --duration" -- "$hb" run "$src/scenes/hover.yaml" --duration 0.005 --out "$tmp/bad10"
expect_message "bad --duration" "--duration: expected dt <= duration"
expect_status 2 "--duration not whole periods" -- "$hb" run "$src/scenes/hover.yaml" --duration 0.015 --out "$tmp/bad10b"
expect_message "--duration not whole periods" "--duration: expected duration to be a whole number of control periods"
expect_status 2 "unknown option" -- "$hb" run "$src/scenes/hover.yaml" --bogus
expect_status 2 "no subcommand" -- "$hb"

touch "$tmp/afile"
expect_status 2 "output not a folder" -- "$hb" run "$src/scenes/hover.yaml" --out "$tmp/afile/sub"
expect_message "output not a folder" "cannot be created"

# --- A run that fails keeps its rows and says so -------------------------------------------------
expect_status 1 "controller error" -- "$hb" run "$src/scenes/hover.yaml" --controller "$build/tests/faulty_plugins/update_error.so" --out "$tmp/cerr" --no-frames --no-movie --no-plots
expect_message "controller error" "update() failed at t = 0.5 s: sensor timeout"
grep -q '"status": "controller_error"' "$tmp/cerr/summary.json" && ok || fail "controller error summary"
[ "$(($(wc -l <"$tmp/cerr/state.csv") - 1))" -eq 50 ] && ok || fail "controller error: 50 rows kept"

# Each runtime fault: exit 1, the plugin and what it did named, summary.json says so, rows kept.
fault() { # NAME PLUGIN MESSAGE ROWS
  expect_status 1 "$1" -- "$hb" run "$src/scenes/hover.yaml" --controller "$build/tests/faulty_plugins/$2.so" --out "$tmp/$2" --no-frames --no-movie --no-plots
  expect_message "$1" "$3"
  grep -q '"status": "controller_error"' "$tmp/$2/summary.json" && ok || fail "$1: summary status"
  grep -qF "$3" "$tmp/$2/summary.json" && ok || fail "$1: summary message"
  [ "$(($(wc -l <"$tmp/$2/state.csv") - 1))" -eq "$4" ] && ok || fail "$1: $4 rows kept, got $(($(wc -l <"$tmp/$2/state.csv") - 1))"
}
fault "NaN from update" nan_output "controller 'nan_output' returned a non-finite ubar3 = nan at t = 0.25 s" 25
fault "exception from update" throws "controller 'throws' update() failed at t = 0.3 s: matrix not invertible in my observer" 30
printf 'controller: {time_limit: 0.3}\nsimulation: {duration: 2}\n' >"$tmp/slow.yaml"
start=$(date +%s)
expect_status 1 "hanging update" -- "$hb" run "$tmp/slow.yaml" --controller "$build/tests/faulty_plugins/slow.so" --out "$tmp/slow" --no-frames --no-movie --no-plots
[ $(( $(date +%s) - start )) -lt 10 ] && ok || fail "hanging update: the run was not stopped by the time limit"
expect_message "hanging update" "controller 'slow': controller update() did not return within controller.time_limit = 0.3 s at t = 0.2 s"
grep -q '"status": "controller_error"' "$tmp/slow/summary.json" && ok || fail "hanging update: summary"
[ "$(($(wc -l <"$tmp/slow/state.csv") - 1))" -eq 20 ] && ok || fail "hanging update: 20 rows kept"

# --- Divergence: the run stops at the sample, names time, quantity and value ---------------------
printf 'initial_state: {theta_deg: [0, 40, 0]}\ncontroller: {plugin: hover_feedforward}\nlimits: {speed: 2}\n' >"$tmp/div.yaml"
expect_status 1 "divergence" -- "$hb" run "$tmp/div.yaml" --out "$tmp/div" --no-frames --no-movie --no-plots
expect_message "divergence" "m/s exceeds limits.speed = 2 m/s"
grep -q '"status": "diverged"' "$tmp/div/summary.json" && ok || fail "divergence summary"
grep -q 'diverged at t = ' "$tmp/div/summary.json" && ok || fail "divergence message names the time"

# --- Signals: SIGINT / SIGTERM finish the sample, say interrupted, exit 130 / 143; SIGKILL leaves
# the previous complete result untouched (a run writes into a staging folder until it ends). ---------
printf 'simulation: {duration: 5000}\n' >"$tmp/long.yaml"
# Waits (up to 30 s) until the run into DIR has written 200 rows in its staging folder, so the
# signal lands mid-flight.
wait_rows() {
  local d; d=$(dirname "$1")/.$(basename "$1").partial-
  for _ in $(seq 300); do
    for f in "$d"*/state.csv; do [ -f "$f" ] && [ "$(wc -l <"$f")" -gt 200 ] && return; done
    sleep 0.1
  done
}
for sig in INT TERM; do
  # env --default-signal: a background job inherits SIGINT ignored, and hummingbird keeps it so.
  env --default-signal=INT "$hb" run "$tmp/long.yaml" --out "$tmp/sig$sig" --no-frames --no-movie --no-plots >/dev/null 2>"$tmp/err" &
  pid=$!
  wait_rows "$tmp/sig$sig"; kill -$sig $pid; wait $pid; got=$?
  want=$([ $sig = INT ] && echo 130 || echo 143)
  [ "$got" -eq "$want" ] && ok || fail "SIG$sig: exit $got, expected $want"
  grep -q '"status": "interrupted"' "$tmp/sig$sig/summary.json" && ok || fail "SIG$sig: summary status"
  grep -q '"stage": "flight"' "$tmp/sig$sig/summary.json" && ok || fail "SIG$sig: summary stage"
  # Only whole rows: every line has 25 fields and the file ends with a newline.
  awk -F, 'NF != 25 { exit 1 }' "$tmp/sig$sig/state.csv" && [ "$(tail -c1 "$tmp/sig$sig/state.csv" | od -An -c | tr -d ' ')" = '\n' ] \
    && ok || fail "SIG$sig: partial row in state.csv"
  [ "$(wc -l <"$tmp/sig$sig/state.csv")" -gt 100 ] && ok || fail "SIG$sig: rows were not kept"
done
# A folder holding a finished run: SIGKILL of a second run into it leaves the finished run as it was.
expect_status 0 "run before SIGKILL" -- "$hb" run "$src/scenes/hover.yaml" --duration 1 --out "$tmp/sigKILL" --no-frames --no-movie --no-plots
before=$(cd "$tmp/sigKILL" && find . -type f -exec md5sum {} + | sort)
"$hb" run "$tmp/long.yaml" --out "$tmp/sigKILL" --no-frames --no-movie --no-plots >/dev/null 2>&1 &
pid=$!
wait_rows "$tmp/sigKILL"; kill -KILL $pid; wait $pid 2>/dev/null
[ "$(cd "$tmp/sigKILL" && find . -type f -exec md5sum {} + | sort)" = "$before" ] && ok || fail "SIGKILL: the previous result changed"
ls -d "$tmp"/.sigKILL.partial-* >/dev/null 2>&1 && ok || fail "SIGKILL: the killed run's rows are not kept in its staging folder"
# The next run into the folder removes the killed run's staging folder (it is marked as ours).
expect_status 0 "run after SIGKILL" -- "$hb" run "$src/scenes/hover.yaml" --duration 1 --out "$tmp/sigKILL" --no-frames --no-movie --no-plots
if ls -d "$tmp"/.sigKILL.partial-* >/dev/null 2>&1; then fail "SIGKILL: stale staging folder not removed"; else ok; fi

# --- Re-running replaces the previous run's own files, and only those --------------------------------
expect_status 0 "run with frames before rerun" -- "$hb" run "$src/scenes/hover.yaml" --controller pd_hover --duration 1 --out "$tmp/rerun" --no-movie --no-plots --quiet
[ "$(ls "$tmp/rerun/frames" | wc -l)" -eq 31 ] && ok || fail "31 frames before the rerun"
expect_status 0 "rerun" -- "$hb" run "$src/scenes/hover.yaml" --controller pd_hover --duration 0.5 --out "$tmp/rerun" --no-movie --no-plots --quiet
[ "$(ls "$tmp/rerun/frames" | wc -l)" -eq 16 ] && ok || fail "stale frames survived a rerun"
[ "$(wc -l <"$tmp/rerun/state.csv")" -eq 52 ] && ok || fail "rerun CSV length"

# --- analyze -------------------------------------------------------------------------------------------
expect_status 0 "analyze" -- "$hb" analyze "$src/scenes/hover.yaml"
for phrase in "1b. u = W s" "1c. det W = 2e-22" "1d. Bounding" "3a. Hover" "3b." "3c. dt = 0.01 s, discretization forward_euler" \
              "Kd =" "closed-loop eigenvalues" "Riccati relative residual"; do
  grep -qF -- "$phrase" "$tmp/out" && ok || fail "analyze output lacks '$phrase'"
done
expect_status 0 "analyze --json" -- "$hb" analyze "$src/scenes/hover.yaml" --json
keys=$(tr -d ' \n' <"$tmp/out" | grep -o '^{.*}$' >/dev/null && awk '/^  "[A-Za-z_]+":/{gsub(/[":]/,"",$1); print $1}' "$tmp/out" | sort | tr '\n' ' ')
[ "$keys" = "Ac Ad Bc Bd Kd Qd Rd W W_inv bounding_examples closed_loop_eigenvalues dare_residual det_W discretization dt hover vehicle " ] \
  && ok || fail "analyze --json keys: $keys"
printf 'controller:\n  plugin: lqr_hover\n  config: {R: [1, 1, 1, 0]}\n' >"$tmp/badr.yaml"
expect_status 2 "analyze bad R" -- "$hb" analyze "$tmp/badr.yaml"
expect_message "analyze bad R" "badr.yaml:3: controller.config: the hover LQR cannot be designed: Rd must be positive definite"
printf 'controller:\n  plugin: lqr_hover\n  config: {Q: [[1, 2], [3, 4]]}\n' >"$tmp/badq2.yaml"
expect_status 2 "analyze bad Q" -- "$hb" analyze "$tmp/badq2.yaml"
expect_message "analyze bad Q" "controller.config: config key 'Q' must be a list of 12 finite numbers"

# --- compare ----------------------------------------------------------------------------------------
expect_status 0 "compare hover" -- "$hb" compare "$src/scenes/hover.yaml" --out "$tmp/cmp"
grep -q "verdict: PASSED" "$tmp/out" && ok || fail "compare verdict"
grep -q '"status": "completed"' "$tmp/cmp/compare.json" && ok || fail "compare.json status"
if command -v gnuplot >/dev/null; then
  [ "$(stat -c %s "$tmp/cmp/plots/compare_errors.png" 2>/dev/null || echo 0)" -gt 10000 ] && ok || fail "compare error plot"
fi
# output.camera: follow renders (and keeps the vehicle in the middle of the frame).
printf 'output: {camera: follow, width: 320, height: 240, fps: 10}\nsimulation: {duration: 0.5}\n' >"$tmp/follow.yaml"
expect_status 0 "camera follow" -- "$hb" run "$tmp/follow.yaml" --out "$tmp/follow" --no-movie --no-plots
[ "$(ls "$tmp/follow/frames" | wc -l)" -eq 6 ] && ok || fail "camera follow: 6 frames"
expect_status 1 "compare gimbal" -- "$hb" compare "$src/scenes/gimbal.yaml" --out "$tmp/gimbal"
grep -q "status: singular: the Euler-angle reference reached |cos theta2| near 0" "$tmp/out" && ok || fail "gimbal message"
grep -q '"status": "singular"' "$tmp/gimbal/compare.json" && ok || fail "gimbal compare.json"
expect_status 1 "compare 1e-15" -- "$hb" compare "$src/scenes/hover.yaml" --tolerance 1e-15 --out "$tmp/cmp15"
expect_status 2 "compare bad mode" -- "$hb" compare "$src/scenes/hover.yaml" --mode sideways
expect_status 2 "compare bad scene" -- "$hb" compare "$tmp/typo.yaml" --out "$tmp/cmpbad"
expect_no_result "compare bad scene" "$tmp/cmpbad"

# --- the rendering module is loaded only by a process that draws -----------------------------------
# LD_DEBUG=libs makes the dynamic loader name every library it loads, dlopen()ed ones included.
loads_render() { LD_DEBUG=libs "$@" 2>&1 >/dev/null | grep -qE 'hummingbird_render\.so|libOSMesa'; }
for what in "run --no-frames --no-movie" "run --no-frames --no-movie --no-plots"; do
  # shellcheck disable=SC2086
  loads_render "$hb" $what "$src/scenes/hover.yaml" --duration 1 --out "$tmp/lazy" --quiet \
    && fail "$what loaded the rendering module" || ok
done
loads_render "$hb" compare "$src/scenes/hover.yaml" --out "$tmp/lazycmp" && fail "compare loaded the rendering module" || ok
loads_render "$hb" analyze "$src/scenes/hover.yaml" && fail "analyze loaded the rendering module" || ok
loads_render "$hb" sweep "$src/sweeps/tiny.yaml" --out "$tmp/lazysweep" --quiet && fail "sweep loaded the rendering module" || ok
# The check can fail: a run that draws frames does load it.
loads_render "$hb" run "$src/scenes/hover.yaml" --duration 0.2 --out "$tmp/lazyframes" --no-movie --no-plots --quiet \
  && ok || fail "a run with frames did not load the rendering module"
# Without the module beside it, a drawing run still flies and writes state.csv, and says why there are
# no frames (an installed module of another version is refused by its version).
mkdir -p "$tmp/bin" && cp "$hb" "$tmp/bin/hummingbird"
expect_status 0 "no rendering module" -- "$tmp/bin/hummingbird" run "$src/scenes/hover.yaml" --duration 0.2 \
  --controller "$build/plugins/lqr_hover.so" --out "$tmp/nomodule" --no-movie --no-plots
if [ ! -e "$(dirname "$hb")/../lib/hummingbird/hummingbird_render.so" ]; then
  grep -qE "rendering failed: the rendering module hummingbird_render.so was not found|not the rendering module of hummingbird" \
    "$tmp/out" "$tmp/err" && ok || fail "no rendering module: no warning: $(cat "$tmp/err")"
  [ -s "$tmp/nomodule/state.csv" ] && ok || fail "no rendering module: no state.csv"
fi


# --- One spelling, one meaning: what the command line and the folder say --------------------------
expect_status 2 "empty --out" -- "$hb" run "$src/scenes/hover.yaml" --out "" --no-frames --no-movie --no-plots
expect_message "empty --out" "--out: expected a folder name, got an empty text"
expect_status 2 "empty compare --out" -- "$hb" compare "$src/scenes/hover.yaml" --out ""
expect_message "empty compare --out" "--out: expected a folder name"
for d in 1e309 -1e309 1e-400; do
  expect_status 2 "--duration $d" -- "$hb" run "$src/scenes/hover.yaml" --duration "$d" --out "$tmp/dur_big"
  grep -qE "outside what a double can hold|positive finite" "$tmp/err" && ok || fail "--duration $d: $(cat "$tmp/err")"
done
for n in 231 232 250 254 300; do
  long=$(printf 'a%.0s' $(seq $n))
  code=2; [ "$n" -le 231 ] && code=0
  expect_status $code "folder name of $n" -- "$hb" run "$src/scenes/hover.yaml" --duration 0.1 --out "$tmp/$long" --no-frames --no-movie --no-plots
  if [ $code -eq 2 ]; then
    expect_message "folder name of $n" "the folder name is $n bytes, too long: the file system allows 255 per name"
    grep -q "lock" "$tmp/err" && fail "folder name of $n: blames a lock file: $(cat "$tmp/err")" || ok
  fi
done
printf 'name: frames\nsimulation: {duration: 1000}\noutput:\n  fps: 30\n' >"$tmp/frames.yaml"
expect_status 2 "frames cap" -- "$hb" run "$tmp/frames.yaml" --out "$tmp/frames"
expect_message "frames cap" "frames.yaml:4: output.fps: duration x fps asks for 30001 frames"
printf 'name: frames2\nsimulation:\n  dt: 0.01\n  duration: 700\n' >"$tmp/frames2.yaml"
expect_status 2 "frames cap, default fps" -- "$hb" run "$tmp/frames2.yaml" --out "$tmp/frames2"
expect_message "frames cap, default fps" "frames2.yaml:4: simulation.duration: duration x fps asks for 21001 frames"
printf 'name: samples\nsimulation:\n  dt: 0.01\n  duration: 100000\n' >"$tmp/samples.yaml"
expect_status 2 "sample cap" -- "$hb" run "$tmp/samples.yaml" --out "$tmp/samples" --no-frames --no-movie
expect_message "sample cap" "samples.yaml:3:7: simulation.dt: duration / dt = 10000000 asks for 10000001 samples"
# A section without the one it needs: a warning naming both; the run still flies.
printf 'name: calm\nsimulation: {duration: 0.1}\nwind: {velocity: [3, 0, 0]}\n' >"$tmp/calm.yaml"
expect_status 0 "wind without aero" -- "$hb" run "$tmp/calm.yaml" --out "$tmp/calm" --no-frames --no-movie --no-plots
expect_message "wind without aero" "hummingbird run: warning: $tmp/calm.yaml:3: wind: has no effect without aero:"
# The name `plugins` lists selects that plugin, even when its file is named otherwise.
HUMMINGBIRD_PLUGIN_PATH="$build/tests/faulty_plugins" "$hb" plugins >"$tmp/plugins.txt" 2>&1
grep -qE "^lqri_hover +abi 1  $build/tests/faulty_plugins/renamed.so" "$tmp/plugins.txt" && ok || fail "plugins: $(cat "$tmp/plugins.txt")"
expect_status 0 "--controller by its listed name" -- env HUMMINGBIRD_PLUGIN_PATH="$build/tests/faulty_plugins" \
  "$hb" run "$src/scenes/hover.yaml" --controller lqri_hover --duration 0.2 --out "$tmp/renamed" --no-frames --no-movie --no-plots
grep -q '"controller": "lqri_hover"' "$tmp/renamed/summary.json" && ok || fail "listed name: summary"
expect_status 2 "an unknown name" -- "$hb" run "$src/scenes/hover.yaml" --controller lqri_hover_nope --out "$tmp/nope"
expect_message "an unknown name" "and for a plugin that reports this name"
# A plugin name with a newline and quotes: run's plots are all drawn, gnuplot says nothing.
expect_status 0 "odd plugin name" -- "$hb" run "$src/scenes/hover.yaml" --controller "$build/tests/faulty_plugins/odd_name.so" \
  --duration 0.5 --out "$tmp/odd" --no-frames --no-movie --quiet
if command -v gnuplot >/dev/null; then
  [ -s "$tmp/odd/plots/position.png" ] && [ -s "$tmp/odd/plots/overview.png" ] && ok || fail "odd plugin name: plots missing: $(cat "$tmp/err")"
  grep -qi "warning" "$tmp/err" && fail "odd plugin name: $(cat "$tmp/err")" || ok
fi
# compare's two modes each get their own default folder; the outputs line lists plots/.
(cd "$tmp" && "$hb" compare "$src/scenes/hover.yaml" --mode replay >"$tmp/cmp1" 2>&1; \
 "$hb" compare "$src/scenes/hover.yaml" --mode closed-loop --no-plots >"$tmp/cmp2" 2>&1)
[ -s "$tmp/output/hover-compare-replay/compare.json" ] && [ -s "$tmp/output/hover-compare-closed-loop/compare.json" ] \
  && ok || fail "compare modes share a folder: $(ls "$tmp/output")"
grep -q '"mode": "replay"' "$tmp/output/hover-compare-replay/compare.json" && ok || fail "replay folder holds another mode"
if command -v gnuplot >/dev/null; then
  grep -q "^outputs: .*compare.json, .*hover-compare-replay/plots/$" "$tmp/cmp1" && ok || fail "compare outputs: $(cat "$tmp/cmp1")"
fi
grep -q "plots/" "$tmp/cmp2" && fail "compare --no-plots lists plots/: $(cat "$tmp/cmp2")" || ok
# --- a re-run that writes less says what went with the previous results ------------------------------
short_run=("$src/scenes/hover.yaml" --duration 0.2 --out "$tmp/rerun" --no-plots)
expect_status 0 "rerun: first" -- "$hb" run "${short_run[@]}"
expect_status 0 "rerun: the same outputs" -- "$hb" run "${short_run[@]}"
grep -q "replaced the previous results" "$tmp/err" && fail "rerun: the same outputs reported as removed" || ok
expect_status 0 "rerun: --no-frames --no-movie" -- "$hb" run "${short_run[@]}" --no-frames --no-movie
if command -v ffmpeg >/dev/null; then gone="frames/, movie.mp4"; else gone="frames/"; fi
expect_message "rerun: --no-frames --no-movie" "hummingbird run: replaced the previous results in $tmp/rerun; this run has no $gone"
[ ! -e "$tmp/rerun/frames" ] && [ ! -e "$tmp/rerun/movie.mp4" ] && ok || fail "rerun: old frames or movie left"

# --- the rendering module: looked for only in the build's or the install's own folder, and checked
# before it is loaded ---------------------------------------------------------------------------
# A copy of the program in $tmp/inst/bin is an installed one: it looks in $tmp/inst/lib/hummingbird
# (then the configured prefix's). Real modules beside it, one and two folders up, are never used.
inst="$tmp/inst"; mod="$inst/lib/hummingbird/hummingbird_render.so"
mkdir -p "$inst/bin" "$inst/lib/hummingbird" && cp "$hb" "$inst/bin/hummingbird"
for stray in "$inst/bin" "$inst" "$tmp"; do cp "$build/hummingbird_render.so" "$stray/"; done
render_case() {  # NAME EXPECTED-TEXT: a drawing run with $mod as it is now.
  rm -rf "$tmp/rc" "$tmp/marker"
  expect_status 0 "module $1" -- env HB_TEST_MARKER="$tmp/marker" timeout 60 "$inst/bin/hummingbird" run \
    "$src/scenes/hover.yaml" --duration 0.2 --controller "$build/plugins/lqr_hover.so" --out "$tmp/rc" --no-plots
  expect_message "module $1" "$2"
  expect_message "module $1 says where it looked" "; looked for:"
  grep -q "^  $mod: " "$tmp/err" && ok || fail "module $1: $mod not named: $(cat "$tmp/err")"
  [ -s "$tmp/rc/state.csv" ] && grep -q '"frames": 0' "$tmp/rc/summary.json" && ok || fail "module $1: no summary"
  [ ! -e "$tmp/rc/frames" ] && [ ! -e "$tmp/rc/movie.partial.mp4" ] && [ ! -e "$tmp/rc/movie.mp4" ] && ok || fail "module $1: frames/ or a movie made"
}
render_case missing "the rendering module hummingbird_render.so was not found; looked for:"
head -c 20000 "$build/hummingbird_render.so" >"$mod"
render_case truncated "$mod: cannot be loaded: truncated"
head -c 100 "$build/hummingbird_render.so" >"$mod"
render_case "cut in its header" "$mod: cannot be loaded: truncated"
rm -f "$mod" && mkfifo "$mod"
render_case FIFO "$mod: is a FIFO, not a regular file"
rm -f "$mod" && mkdir "$mod"
render_case directory "$mod: is a directory"
rmdir "$mod" && cp "$build/plugins/lqr_hover.so" "$mod"
render_case "a controller plugin" "$mod: not a Hummingbird rendering module: it has no version string"
cp "$build/tests/faulty_plugins/wrong_render_version.so" "$mod"
render_case "of another version" "$mod: the rendering module of 'hummingbird 0.0.1-other', this program is 'hummingbird "
[ ! -e "$tmp/marker" ] && ok || fail "the wrong-version module's constructor ran"
# The marker can be written: a module of this version is loaded (and then refused for lacking create).
cp "$build/tests/faulty_plugins/no_render_create.so" "$mod"
render_case "without create" "$mod: not a Hummingbird rendering module: it has no function 'hb_render_module_create'"
[ -e "$tmp/marker" ] && ok || fail "the marker of a loaded module was not written"
# The real module there is used: frames.
cp "$build/hummingbird_render.so" "$mod"
expect_status 0 "installed module" -- "$inst/bin/hummingbird" run "$src/scenes/hover.yaml" --duration 0.2 \
  --controller "$build/plugins/lqr_hover.so" --out "$tmp/rc" --no-plots
[ "$(ls "$tmp/rc/frames" | wc -l)" -gt 0 ] && ok || fail "installed module: no frames: $(cat "$tmp/err")"

echo "$passes passed, $fails failed"
[ "$fails" -eq 0 ]
