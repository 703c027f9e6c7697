#!/usr/bin/env bash
# Trust, class by class (issue "never touch what we did not write, stop on every signal, bounded
# work for any input, honest results on a full disk"). Each section states its invariant and tries
# it across several inputs. Usage: trust_test.sh BUILD_DIR SOURCE_DIR
set -u
build=$1; src=$2
hb="$build/hummingbird"
tmp=$(mktemp -d)
cleanup() {
  mountpoint -q "$tmp/small" 2>/dev/null && umount "$tmp/small"
  pkill -f "hb_fake_$$" 2>/dev/null
  rm -rf "$tmp"
}
trap cleanup EXIT
. "$src/tests/cli_lib.sh"
short=(--duration 0.5 --no-frames --no-movie --no-plots --quiet)
hover="$src/scenes/hover.yaml"

# --- 1. The program deletes only what it wrote ------------------------------------------------------
# Invariant: a folder holding anything an earlier run of the same command did not write is refused
# (exit 2) and left byte for byte as it was; with --force the results go beside it, untouched.
foreign_case() { # NAME SETUP-COMMAND (run inside the folder)
  local d="$tmp/foreign_$1"
  mkdir -p "$d" && (cd "$d" && eval "$2")
  local before; before=$(tree_sum "$d"); local listing; listing=$(cd "$d" && find . | sort)
  expect_status 2 "foreign $1" -- "$hb" run "$hover" --out "$d" "${short[@]}"
  expect_message "foreign $1" "did not write"
  expect_message "foreign $1" "--force"
  [ "$(tree_sum "$d")" = "$before" ] && [ "$(cd "$d" && find . | sort)" = "$listing" ] && ok || fail "foreign $1: folder changed"
  # With --force: results beside the user's files, which stay as they were.
  expect_status 0 "force $1" -- "$hb" run "$hover" --out "$d" "${short[@]}" --force
  [ -f "$d/state.csv" ] && [ -f "$d/summary.json" ] && ok || fail "force $1: no results"
  (cd "$d" && eval "$3") && ok || fail "force $1: the user's files changed"
  # A second forced run replaces only its own files.
  expect_status 0 "force again $1" -- "$hb" run "$hover" --out "$d" "${short[@]}" --force
  (cd "$d" && eval "$3") && ok || fail "force again $1: the user's files changed"
}
foreign_case figures 'echo fig >figure1.png; mkdir notes; echo n >notes/a.txt' \
  '[ "$(cat figure1.png)" = fig ] && [ "$(cat notes/a.txt)" = n ]'
foreign_case hidden 'echo h >.keep' '[ "$(cat .keep)" = h ]'
foreign_case symlink 'echo t >../symlink_target; ln -s ../symlink_target link' '[ -L link ] && [ "$(cat ../symlink_target)" = t ]'
# A file the user added into an earlier run's own folder (frames/) makes that run's frames not ours.
d="$tmp/added"
expect_status 0 "run before adding" -- "$hb" run "$hover" --out "$d" --duration 0.5 --no-movie --no-plots --quiet
echo mine >"$d/frames/my_note.txt"
expect_status 2 "file added to frames" -- "$hb" run "$hover" --out "$d" "${short[@]}"
expect_message "file added to frames" "frames/my_note.txt"
# Even with --force a name we write is not taken from a file we did not write.
expect_status 2 "force never replaces frames/" -- "$hb" run "$hover" --out "$d" "${short[@]}" --force
[ "$(cat "$d/frames/my_note.txt")" = mine ] && ok || fail "force: the user's file in frames/ changed"
# A result file edited since the run wrote it is the user's now: refused, and kept as edited.
d="$tmp/edited"
expect_status 0 "run before editing" -- "$hb" run "$hover" --out "$d" "${short[@]}"
echo "my annotation" >>"$d/state.csv"
expect_status 2 "edited result" -- "$hb" run "$hover" --out "$d" "${short[@]}"
expect_message "edited result" "changed since"
tail -1 "$d/state.csv" | grep -q "my annotation" && ok || fail "edited result: the user's edit was lost"
# A forged manifest that names the user's files (or reaches outside) does not make them ours.
d="$tmp/forged"
mkdir -p "$d" && echo thesis >"$d/thesis.pdf" && echo outside >"$tmp/outside.txt"
printf '{"command": "run", "files": [{"path": "thesis.pdf", "size": 7, "mtime_s": 0, "mtime_ns": 0}, {"path": "../outside.txt"}]}\n' >"$d/.hummingbird-run.json"
expect_status 2 "forged manifest" -- "$hb" run "$hover" --out "$d" "${short[@]}"
before=$(tree_sum "$d")
expect_status 2 "forged manifest, --force" -- "$hb" run "$hover" --out "$d" "${short[@]}" --force
expect_message "forged manifest, --force" "'.hummingbird-run.json' there was not written"
[ "$(tree_sum "$d")" = "$before" ] && [ "$(cat "$tmp/outside.txt")" = outside ] && ok || fail "forged manifest: a user's file changed"
# compare into a run's folder: the run's files are not compare's.
d="$tmp/runfolder"
expect_status 0 "a run" -- "$hb" run "$hover" --out "$d" "${short[@]}"
before=$(tree_sum "$d")
expect_status 2 "compare --out a run's folder" -- "$hb" compare "$hover" --out "$d" --no-plots
[ "$(tree_sum "$d")" = "$before" ] && ok || fail "compare changed a run's folder"
# Scene names that would resolve outside output/ are refused.
mkdir -p "$tmp/names" && cd "$tmp/names"
for n in . .. .hidden -dash; do
  printf 'name: "%s"\nsimulation: {duration: 0.1}\n' "$n" >"$tmp/names/scene.yaml"
  expect_status 2 "scene name '$n'" -- "$hb" run "$tmp/names/scene.yaml" --no-frames --no-movie --no-plots
  expect_message "scene name '$n'" "name"
done
printf 'simulation: {duration: 0.1}\n' >"$tmp/names/..yaml"
expect_status 2 "file stem '.'" -- "$hb" run "$tmp/names/..yaml" --no-frames --no-movie --no-plots
[ -z "$(ls -A "$tmp/names" | grep -v -e '^scene.yaml$' -e '^..yaml$')" ] && ok || fail "names: something was written: $(ls -A "$tmp/names")"
cd "$tmp"
# A controller other than the scene's writes to its own default folder.
mkdir -p "$tmp/defaults" && cd "$tmp/defaults"
expect_status 0 "default folder, scene's controller" -- "$hb" run "$hover" "${short[@]}"
expect_status 0 "default folder, --controller pd_hover" -- "$hb" run "$hover" "${short[@]}" --controller pd_hover
[ -f output/hover/summary.json ] && [ -f output/hover-pd_hover/summary.json ] && ok || fail "default folders: $(ls output)"
grep -q '"controller": "lqr_hover"' output/hover/summary.json && ok || fail "--controller replaced the scene's results"
cd "$tmp"
# Two runs into one folder at once: the second is refused while the first holds it.
printf 'simulation: {duration: 5000}\n' >"$tmp/long.yaml"
"$hb" run "$tmp/long.yaml" --out "$tmp/busy" --no-frames --no-movie --no-plots >/dev/null 2>&1 &
pid=$!
for _ in $(seq 100); do ls "$tmp"/.busy.partial-*/state.csv >/dev/null 2>&1 && break; sleep 0.1; done
expect_status 2 "concurrent run" -- "$hb" run "$hover" --out "$tmp/busy" "${short[@]}"
expect_message "concurrent run" "in use by another hummingbird process (pid $pid)"
kill -TERM $pid; wait $pid
grep -q '"status": "interrupted"' "$tmp/busy/summary.json" && ok || fail "concurrent: the first run's summary"
# After a refused run (exit 2) the previous results are untouched and self-consistent.
d="$tmp/keep"
expect_status 0 "run to keep" -- "$hb" run "$hover" --out "$d" "${short[@]}"
before=$(tree_sum "$d")
printf 'vehicle: {mass: -1}\n' >"$tmp/bad_mass.yaml"
expect_status 2 "refused over a result: bad scene" -- "$hb" run "$tmp/bad_mass.yaml" --out "$d" "${short[@]}"
expect_status 2 "refused over a result: bad plugin" -- "$hb" run "$hover" --out "$d" "${short[@]}" --controller "$tmp/nothing.so"
expect_status 2 "refused over a result: bad --duration" -- "$hb" run "$hover" --out "$d" --duration 1e12 --no-frames
[ "$(tree_sum "$d")" = "$before" ] && ok || fail "a refused run changed the previous results"
rows=$(($(wc -l <"$d/state.csv") - 1))
grep -q "\"samples\": $rows," "$d/summary.json" && ok || fail "kept results are not self-consistent"
ls -a "$tmp" | grep -q '\.partial-' && fail "a refused run left a staging folder: $(ls -a "$tmp")" || ok

# Symbolic links are never followed: a plots/ that links to the user's figures is not ours.
d="$tmp/linked"
expect_status 0 "run before linking" -- "$hb" run "$hover" --out "$d" --duration 0.5 --no-frames --no-movie --quiet
mkdir -p "$tmp/paper" && cp "$d"/plots/*.png "$tmp/paper/" && rm -r "$d/plots" && ln -s ../paper "$d/plots"
paper=$(tree_sum "$tmp/paper")
expect_status 2 "symlinked plots/" -- "$hb" run "$hover" --out "$d" --duration 0.5 --no-frames --no-movie --quiet
expect_message "symlinked plots/" "'plots'"
expect_status 2 "symlinked plots/, --force" -- "$hb" run "$hover" --out "$d" --duration 0.5 --no-frames --no-movie --quiet --force
[ "$(tree_sum "$tmp/paper")" = "$paper" ] && [ "$(ls "$tmp/paper" | wc -l)" -eq 7 ] && ok || fail "symlinked plots/: the linked figures changed"
# The lock beside the folder is never written through a link or over someone's file.
mkdir -p "$tmp/locks" && echo "precious data" >"$tmp/locks/precious.txt" && ln -s precious.txt "$tmp/locks/.res.lock"
echo "my notes" >"$tmp/locks/.res2.lock"
expect_status 2 "lock is a link" -- "$hb" run "$hover" --out "$tmp/locks/res" "${short[@]}"
expect_message "lock is a link" "is not a Hummingbird lock file"
expect_status 2 "lock holds text" -- "$hb" run "$hover" --out "$tmp/locks/res2" "${short[@]}"
[ "$(cat "$tmp/locks/precious.txt")" = "precious data" ] && [ "$(cat "$tmp/locks/.res2.lock")" = "my notes" ] && ok || fail "a lock name overwrote a user's file"
# A folder named like a staging folder, without our marker, is the user's.
mkdir -p "$tmp/stage/.res.partial-1" && echo chapter >"$tmp/stage/.res.partial-1/chapter.tex"
expect_status 0 "user's .partial folder" -- "$hb" run "$hover" --out "$tmp/stage/res" "${short[@]}"
[ "$(cat "$tmp/stage/.res.partial-1/chapter.tex" 2>/dev/null)" = chapter ] && ok || fail "a user's .partial folder was removed"
# A file added to the folder during a run stays where it was put.
d="$tmp/during"
expect_status 0 "run before adding during" -- "$hb" run "$hover" --out "$d" "${short[@]}"
"$hb" run "$hover" --out "$d" --duration 30 --no-frames --no-movie --no-plots --quiet >/dev/null 2>&1 &
pid=$!
for _ in $(seq 100); do compgen -G "$tmp/.during.partial-*/state.csv" >/dev/null && break; sleep 0.05; done
echo "my notes" >"$d/notes.txt"
wait $pid; got=$?
[ "$got" -eq 0 ] && [ "$(cat "$d/notes.txt" 2>/dev/null)" = "my notes" ] && grep -q '"samples": 3001' "$d/summary.json" \
  && ok || fail "a file added during the run: exit $got, $(ls -A "$d")"
# A result the user edits while the next run is going is the user's: kept as edited.
d="$tmp/editing"
expect_status 0 "run before editing during" -- "$hb" run "$hover" --out "$d" "${short[@]}"
"$hb" run "$hover" --out "$d" --duration 30 --no-frames --no-movie --no-plots --quiet >/dev/null 2>&1 &
pid=$!
for _ in $(seq 100); do compgen -G "$tmp/.editing.partial-*/state.csv" >/dev/null && break; sleep 0.05; done
echo "MY ANNOTATION" >>"$d/state.csv"
wait $pid
grep -q "MY ANNOTATION" "$d/state.csv" && ok || fail "an edit made during the run was lost"
# A run into n/a does not touch the staging folder of a run going on into n/a.partial-1.
mkdir -p "$tmp/nest"
"$hb" run "$hover" --out "$tmp/nest/a.partial-1" --duration 20 --no-frames --no-movie --no-plots --quiet >/dev/null 2>&1 &
pid=$!
for _ in $(seq 100); do compgen -G "$tmp/nest/.a.partial-1.partial-*/state.csv" >/dev/null && break; sleep 0.05; done
expect_status 0 "run beside a look-alike" -- "$hb" run "$hover" --out "$tmp/nest/a" "${short[@]}"
wait $pid; got=$?
[ "$got" -eq 0 ] && [ -f "$tmp/nest/a.partial-1/summary.json" ] && ok || fail "a look-alike staging folder was removed: exit $got"
# An empty folder the user made keeps its inode, owner and mode; so does the working folder.
mkdir -p "$tmp/private" && chmod 0700 "$tmp/private"
inode=$(stat -c '%i %a' "$tmp/private")
expect_status 0 "empty private folder" -- "$hb" run "$hover" --out "$tmp/private" "${short[@]}"
[ "$(stat -c '%i %a' "$tmp/private")" = "$inode" ] && [ -f "$tmp/private/summary.json" ] && ok || fail "the empty folder was replaced: $(stat -c '%i %a' "$tmp/private") was $inode"
mkdir -p "$tmp/here" && (cd "$tmp/here" && "$hb" run "$hover" --out . "${short[@]}" >/dev/null 2>&1 && touch still_here) \
  && [ -f "$tmp/here/still_here" ] && [ -f "$tmp/here/summary.json" ] && ok || fail "--out . left the working folder deleted"
# With --force, a manifest's temporary name that is a link does not write through the link.
mkdir -p "$tmp/mtmp" && echo mine >"$tmp/mtmp/x.txt" && echo "precious two" >"$tmp/precious2.txt" && ln -s ../precious2.txt "$tmp/mtmp/.hummingbird-run.json.tmp"
expect_status 0 "manifest tmp link, --force" -- "$hb" run "$hover" --out "$tmp/mtmp" "${short[@]}" --force
[ "$(cat "$tmp/precious2.txt")" = "precious two" ] && [ -L "$tmp/mtmp/.hummingbird-run.json.tmp" ] && ok || fail "the manifest was written through a link"

# --- 2. Every stop is honoured, at every stage ------------------------------------------------------
# Invariant: SIGINT/SIGTERM end the run within a second or two whatever it is doing, exit 130/143,
# summary.json says interrupted and the stage, whole rows only, no child process left behind.
mkdir -p "$tmp/bin"
fake() { # NAME BODY: a stand-in program on PATH, named so pkill/pgrep can find it.
  printf '#!/usr/bin/env bash\n# hb_fake_%s\n%s\n' "$$" "$2" >"$tmp/bin/$1"; chmod +x "$tmp/bin/$1"
}
stop_case() { # NAME SIGNAL STAGE WAIT-FOR-GLOB PATH-PREFIX SCENE ARGS...
  local name=$1 sig=$2 stage=$3 glob=$4 pathp=$5 scene=$6; shift 6
  local d="$tmp/stop_$name"
  # env --default-signal: a background job inherits SIGINT ignored, and hummingbird keeps it so.
  PATH="$pathp:$PATH" env --default-signal=INT "$hb" run "$scene" --out "$d" --quiet "$@" >/dev/null 2>"$tmp/stop_err" &
  local pid=$!
  for _ in $(seq 300); do compgen -G "$tmp/.stop_$name.partial-*/$glob" >/dev/null && break; sleep 0.1; done
  sleep 0.3
  local t0; t0=$(date +%s.%N)
  kill -"$sig" $pid; wait $pid; local got=$?
  local took; took=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }')
  local want; want=$(case $sig in INT) echo 130 ;; HUP) echo 129 ;; *) echo 143 ;; esac)
  [ "$got" -eq "$want" ] && ok || fail "stop $name: exit $got, expected $want: $(cat "$tmp/stop_err")"
  awk -v t="$took" 'BEGIN { exit !(t < 5) }' && ok || fail "stop $name: took $took s"
  echo "stop $name ($stage): ended $took s after SIG$sig"
  grep -q '"status": "interrupted"' "$d/summary.json" && ok || fail "stop $name: summary status"
  grep -q "\"stage\": \"$stage\"" "$d/summary.json" && ok || fail "stop $name: stage is not $stage: $(grep stage "$d/summary.json")"
  whole_rows "stop $name" "$d/state.csv"
  sleep 0.2
  if pgrep -f "hb_fake_$$" >/dev/null; then fail "stop $name: a child process was left running"; pkill -f "hb_fake_$$"; else ok; fi
  [ ! -e "$d/movie.partial.mp4" ] && [ ! -e "$d/movie.mp4" ] && ok || fail "stop $name: a partial movie was left"
}
stop_case flight TERM flight state.csv "" "$tmp/long.yaml" --no-frames --no-movie --no-plots
# One 50 s control period of a violent tumble at a tight accuracy: the stop lands inside stepTo.
printf 'simulation: {duration: 100, dt: 50, accuracy: 1.0e-13}\ninitial_state: {w: [50, 30, 80]}\ncontroller: {plugin: hover_feedforward}\nlimits: {angular_speed: 1e6, position: 1e9, speed: 1e9}\n' >"$tmp/slowstep.yaml"
stop_case integrator_step INT flight state.csv "" "$tmp/slowstep.yaml" --no-frames --no-movie --no-plots
printf 'simulation: {duration: 60}\noutput: {width: 640, height: 360}\n' >"$tmp/frames.yaml"
stop_case rendering TERM rendering "frames/frame_00010.png" "" "$tmp/frames.yaml" --no-movie --no-plots
# ffmpeg that never reads: the frame pipe fills; the stop still ends it, and ffmpeg with it.
fake ffmpeg 'exec sleep 300'
stop_case encoding INT encoding "frames/frame_00001.png" "$tmp/bin" "$tmp/frames.yaml" --no-plots
fake gnuplot 'exec sleep 300'
# plots/ is made when the plotting begins (the run's gnuplots start with the flight, so a started
# gnuplot says nothing; state.csv is there from the flight's start).
stop_case plotting TERM plotting "plots" "$tmp/bin" "$hover" --duration 1 --no-frames --no-movie
# A controller hanging inside update() with a long time limit: the watchdog ends the run on a stop.
printf 'controller: {time_limit: 600}\nsimulation: {duration: 2}\n' >"$tmp/hang.yaml"
stop_case in_controller TERM flight state.csv "" "$tmp/hang.yaml" --controller "$build/tests/faulty_plugins/slow.so" --no-frames --no-movie --no-plots
# A create() that hangs: held to controller.time_limit (exit 2, nothing written), and a stop ends it.
d="$tmp/create_hang"
expect_status 0 "run before slow create" -- "$hb" run "$hover" --out "$d" "${short[@]}"
before=$(tree_sum "$d")
printf 'controller: {time_limit: 0.5}\nsimulation: {duration: 1}\n' >"$tmp/tl.yaml"
expect_status 2 "create past its time limit" -- timeout 20 "$hb" run "$tmp/tl.yaml" --out "$d" --controller "$build/tests/faulty_plugins/slow_create.so" "${short[@]}"
expect_message "create past its time limit" "controller create() did not return within controller.time_limit = 0.5 s"
# The stop is sent once create() has begun (its marker), with a time limit far off: a fixed sleep of
# 1 s raced the default 1 s limit on a loaded machine, and the limit's exit 2 came first.
printf 'controller: {time_limit: 60}\nsimulation: {duration: 1}\n' >"$tmp/tl60.yaml"
rm -f "$tmp/create_begun"
HB_TEST_MARKER="$tmp/create_begun" "$hb" run "$tmp/tl60.yaml" --out "$d" \
  --controller "$build/tests/faulty_plugins/slow_create.so" "${short[@]}" >/dev/null 2>"$tmp/err" &
pid=$!
for ((i = 0; i < 200; i++)); do [ -s "$tmp/create_begun" ] && break; sleep 0.05; done
t0=$(date +%s.%N); kill -TERM $pid; wait $pid; got=$?
took=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }')
[ "$got" -eq 143 ] && awk -v t="$took" 'BEGIN { exit !(t < 3) }' && ok || fail "stop in create(): exit $got after $took s"
echo "stop in create(): ended $took s after SIGTERM"
[ "$(tree_sum "$d")" = "$before" ] && ok || fail "stop in create(): the previous results changed"
# A stop while the scene is still being read (a pipe that never ends) is a stop, not bad input.
"$hb" run <(sleep 30) --out "$tmp/pipe" "${short[@]}" >/dev/null 2>"$tmp/err" &
pid=$!; sleep 1; kill -TERM $pid; wait $pid; got=$?
[ "$got" -eq 143 ] && ok || fail "stop while reading the scene: exit $got: $(cat "$tmp/err")"
# SIGHUP (the terminal closed) stops like SIGTERM, with the results kept.
stop_case hangup HUP flight state.csv "" "$tmp/long.yaml" --no-frames --no-movie --no-plots
# An ffmpeg that stops reading (or cannot encode): a warning naming it, the rest completes.
for kind in exits_at_once reads_then_exits; do
  case $kind in
    exits_at_once) fake ffmpeg 'echo "Unknown encoder libx264" >&2; exit 1' ;;
    reads_then_exits) fake ffmpeg 'head -c 100000 >/dev/null; echo "fake ffmpeg gave up" >&2; exit 1' ;;
  esac
  d="$tmp/ffmpeg_$kind"
  PATH="$tmp/bin:$PATH" expect_status 0 "ffmpeg $kind" -- "$hb" run "$hover" --out "$d" --duration 1 --quiet --no-plots
  expect_message "ffmpeg $kind" "warning: ffmpeg"
  grep -q '"status": "completed"' "$d/summary.json" && ok || fail "ffmpeg $kind: not completed"
  grep -q 'ffmpeg' "$d/summary.json" && ok || fail "ffmpeg $kind: summary warnings do not name ffmpeg"
  [ "$(ls "$d/frames" | wc -l)" -eq 31 ] && ok || fail "ffmpeg $kind: frames missing"
  [ ! -e "$d/movie.mp4" ] && [ ! -e "$d/movie.partial.mp4" ] && ok || fail "ffmpeg $kind: a movie file was left"
done
rm -f "$tmp/bin/ffmpeg" "$tmp/bin/gnuplot"

# --- 3. Bounded work and memory for any accepted input ----------------------------------------------
# Invariant: what is accepted finishes in time proportional to what was asked; beyond the caps,
# exit 2 naming the key.
cap_case() { # NAME KEY-IN-MESSAGE YAML [ARGS...]
  local name=$1 key=$2 yaml=$3; shift 3
  printf '%b' "$yaml" >"$tmp/cap.yaml"
  expect_status 2 "cap $name" -- timeout 20 "$hb" run "$tmp/cap.yaml" --out "$tmp/cap_$name" --quiet "$@"
  expect_message "cap $name" "$key"
  expect_no_result "cap $name" "$tmp/cap_$name"
}
cap_case duration_option "--duration" 'name: c\n' --duration 1e12 --no-frames
cap_case duration_option_inf "--duration" 'name: c\n' --duration inf --no-frames
cap_case duration_option_nan "--duration" 'name: c\n' --duration nan --no-frames
cap_case frames "output.fps" 'simulation: {duration: 10000}\noutput: {fps: 1000}\n'
cap_case frames_by_duration_option "output.fps" 'name: c\n' --duration 3000
expect_status 0 "no frame cap without frames" -- timeout 120 "$hb" run "$hover" --out "$tmp/nocap" --duration 700 --no-frames --no-movie --no-plots --quiet
# A far hover target: the ground grid grows its spacing instead of its line count.
printf 'controller: {plugin: lqr_hover, config: {o_des: [30000, -20000, 0]}}\nsimulation: {duration: 0.5}\noutput: {width: 320, height: 180}\nlimits: {position: 1e9}\n' >"$tmp/far.yaml"
t0=$(date +%s)
expect_status 0 "far target renders" -- timeout 60 "$hb" run "$tmp/far.yaml" --out "$tmp/far" --no-plots --no-movie --quiet
echo "far target: rendered in $(( $(date +%s) - t0 )) s"
# One control period that would need more Simbody steps than the budget: stopped as diverged.
t0=$(date +%s)
expect_status 1 "step budget" -- timeout 300 "$hb" run "$tmp/slowstep.yaml" --out "$tmp/budget" --no-frames --no-movie --no-plots --quiet
expect_message "step budget" "needed more than 200000 steps for one control period"
grep -q '"status": "diverged"' "$tmp/budget/summary.json" && ok || fail "step budget: summary status"
echo "step budget: stopped after $(( $(date +%s) - t0 )) s"
# compare's --tolerance must be a positive finite number.
for tol in nan inf 0 -1 abc 1e-320; do
  expect_status 2 "--tolerance $tol" -- "$hb" compare "$hover" --tolerance "$tol" --out "$tmp/tol" --no-plots
  expect_message "--tolerance $tol" "--tolerance"
done
# compare holds controllers to controller.time_limit too.
printf 'controller: {time_limit: 0.3}\nsimulation: {duration: 2}\n' >"$tmp/slowc.yaml"
t0=$(date +%s)
expect_status 1 "compare time limit" -- timeout 30 "$hb" compare "$tmp/slowc.yaml" --controller "$build/tests/faulty_plugins/slow.so" --out "$tmp/slowc" --no-plots
expect_message "compare time limit" "did not return within controller.time_limit = 0.3 s"
[ $(( $(date +%s) - t0 )) -lt 15 ] && ok || fail "compare time limit: not enforced in time"
grep -q '"status": "sim_failed"' "$tmp/slowc/compare.json" && ok || fail "compare time limit: compare.json"

# --- 4. A full disk is an honest failure -------------------------------------------------------------
# Invariant: exit 1 with the file and 'No space left on device', whole rows only, no temporary
# files, a summary.json when space allows.
if [ "$(id -u)" -eq 0 ] && mkdir -p "$tmp/small" && mount -t tmpfs -o size=2m tmpfs "$tmp/small" 2>/dev/null; then
  full_case() { # NAME RESULT-JSON CSV COMMAND...
    local name=$1 json=$2 csv=$3; shift 3
    local d="$tmp/small/$name"
    expect_status 1 "full disk $name" -- "$@" --out "$d"
    expect_message "full disk $name" "No space left on device"
    [ -f "$d/$json" ] && grep -q '"status": "output_error"' "$d/$json" && ok || fail "full disk $name: $json missing or wrong: $(ls -A "$d" 2>&1)"
    grep -q 'No space left on device' "$d/$json" && ok || fail "full disk $name: $json does not say why"
    [ ! -e "$d/$csv" ] || whole_rows "full disk $name" "$d/$csv"
    local stray; stray=$(find "$tmp/small" -name '*.reserved' -o -name '*.partial*' -o -name '*.tmp' | head -3)
    [ -z "$stray" ] && ok || fail "full disk $name: stray files: $stray"
    rm -rf "$d" "$tmp/small"/.[!.]*
  }
  full_case frames summary.json state.csv "$hb" run "$hover" --quiet --no-movie --no-plots
  full_case csv summary.json state.csv "$hb" run "$tmp/long.yaml" --duration 400 --quiet --no-frames --no-movie --no-plots
  full_case compare compare.json compare.csv "$hb" compare "$tmp/long.yaml" --no-plots
  # The disk fills while gnuplot draws, or while ffmpeg encodes: neither reports it, so each picture
  # and the movie are checked; none is ever left cut short.
  fill_leaving() { rm -rf "$tmp/small"/* "$tmp/small"/.[!.]*; dd if=/dev/zero of="$tmp/small/filler" bs=4k 2>/dev/null; truncate -s "-$1K" "$tmp/small/filler"; }
  for c in "plots 1150 --no-movie" "movie 1150 --no-plots"; do
    set -- $c
    fill_leaving "$2"
    d="$tmp/small/$1"
    expect_status 1 "full disk while $1" -- "$hb" run "$hover" --out "$d" --quiet --no-frames "$3"
    expect_message "full disk while $1" "No space left on device"
    grep -q '"status": "output_error"' "$d/summary.json" && ok || fail "full disk while $1: summary"
    for png in "$d"/plots/*.png; do
      [ -e "$png" ] || continue
      [ "$(tail -c 8 "$png" | head -c 4)" = IEND ] && ok || fail "full disk while $1: $png is cut short"
    done
    if [ -e "$d/movie.mp4" ]; then ffprobe -v error "$d/movie.mp4" && ok || fail "full disk while $1: movie.mp4 is broken"; fi
    if grep -q "partial-" "$tmp/err"; then fail "full disk while $1: the message names the staging folder: $(cat "$tmp/err")"; else ok; fi
  done
  # A sweep whose kept flight records fill the disk: exit 1, no flight folder left half written.
  printf 'scene: %s\nvary:\n  - key: initial_state.theta_deg[2]\n    grid: {from: 10, to: 10, count: 1}\n' "$hover" >"$tmp/one_sweep.yaml"
  fill_leaving 800
  expect_status 1 "full disk, sweep flights" -- "$hb" sweep "$tmp/one_sweep.yaml" --out "$tmp/small/s" --keep all --jobs 1 --quiet
  expect_message "full disk, sweep flights" "No space left on device"
  if grep -q "partial-" "$tmp/err"; then fail "full disk, sweep: the message names the staging folder"; else ok; fi
  for f in "$tmp/small/s"/flights/*/; do
    [ -d "$f" ] || continue
    [ -f "$f/state.csv" ] && [ -f "$f/summary.json" ] && ok || fail "full disk, sweep: $f is half written"
  done
  rm -rf "$tmp/small"/* "$tmp/small"/.[!.]*
  # Already full before the run: refused as an output folder that cannot be written.
  dd if=/dev/zero of="$tmp/small/filler" bs=64k 2>/dev/null
  expect_status 2 "disk full before the run" -- "$hb" run "$hover" --out "$tmp/small/x" "${short[@]}"
  expect_message "disk full before the run" "No space left on device"
  umount "$tmp/small"
else
  echo "SKIPPED: full-disk tests need root to mount a 2 MB tmpfs"
fi

# --- 5. Paths reach helper programs safely; messages name the real cause -------------------------------
# Invariant: any output path gives the plots (six figures as PNG and PDF, and the overview: 14 files)
# and the movie; no path is parsed as gnuplot or ffmpeg syntax or as an option.
for name in "it's here" "with space" $'new\nline\nsystem "touch '"$tmp"'/pwned"' "-dash" "quote\"d" 'back\slash'; do
  d="$tmp/paths/$name"
  expect_status 0 "path '$name'" -- "$hb" run "$hover" --out "$d" --duration 1 --quiet --no-frames
  [ "$(ls "$d/plots" 2>/dev/null | wc -l)" -eq 14 ] && ok || fail "path '$name': $(ls "$d/plots" 2>&1 | wc -l) plots; $(cat "$tmp/err")"
  [ -s "$d/movie.mp4" ] && ok || fail "path '$name': no movie"
done
[ ! -e "$tmp/pwned" ] && ok || fail "a path ran gnuplot commands"
# Text that is not UTF-8 (a file name, a path) is kept in the results, never an internal error.
cp "$hover" "$tmp/sc"$'\xff'".yaml" 2>/dev/null
printf 'name: utf\nsimulation: {duration: 0.5}\n' >"$tmp/sc"$'\xff'".yaml"
expect_status 0 "non-UTF-8 scene path" -- "$hb" run "$tmp/sc"$'\xff'".yaml" --out "$tmp/utf" --no-frames --no-movie --no-plots --quiet
python3 -c 'import json,sys; json.load(open(sys.argv[1]))' "$tmp/utf/summary.json" 2>/dev/null && ok || fail "non-UTF-8 scene path: summary.json is not valid JSON"
# A foreign symbolic link is named by its own name, not its target.
mkdir -p "$tmp/namedlink" && ln -s ../paper "$tmp/namedlink/figures"
expect_status 2 "link named" -- "$hb" run "$hover" --out "$tmp/namedlink" "${short[@]}"
expect_message "link named" "('figures')"
# A huge controller config still leaves room for summary.json on a full disk (tested in section 4).
# Wrong causes, named right.
mkdir -p "$tmp/adir"
expect_status 2 "scene is a directory" -- "$hb" run "$tmp/adir" "${short[@]}"
expect_message "scene is a directory" "directory"
expect_status 2 "scene is /dev/zero" -- timeout 10 "$hb" run /dev/zero "${short[@]}"
expect_message "scene is /dev/zero" "not a regular file"
expect_status 2 "plugin is a directory" -- "$hb" run "$hover" "${short[@]}" --controller "$tmp/adir"
expect_message "plugin is a directory" "--controller: controller plugin '$tmp/adir' is a directory"
expect_status 2 "plugin is /dev/zero" -- "$hb" run "$hover" "${short[@]}" --controller /dev/zero
expect_message "plugin is /dev/zero" "--controller: controller plugin '/dev/zero' is a character device"
printf 'controller: {plugin: pd_hover, config: {kp: 3}}\n' >"$tmp/cfg.yaml"
expect_status 2 "config error" -- "$hb" run "$tmp/cfg.yaml" "${short[@]}" --out "$tmp/cfg"
expect_message "config error" "cfg.yaml:1: controller.config: "
printf 'vehicle: {kF: 1e308}\n' >"$tmp/kf.yaml"
expect_status 2 "kF overflow" -- "$hb" run "$tmp/kf.yaml" "${short[@]}" --out "$tmp/kf"
if grep -q "nan" "$tmp/err"; then fail "kF overflow: message shows nan: $(cat "$tmp/err")"; else ok; fi
expect_message "kF overflow" "vehicle.kF"
# A camera looking straight down (view parallel to up) still draws the vehicle.
printf 'output: {width: 320, height: 180, camera: {position: [0, 0, -4], target: [0, 0, 0]}}\nsimulation: {duration: 0.1}\ninitial_state: {o: [0, 0, 0]}\n' >"$tmp/topdown.yaml"
expect_status 0 "top-down camera" -- "$hb" run "$tmp/topdown.yaml" --out "$tmp/topdown" --no-movie --no-plots --quiet
[ "$(stat -c %s "$tmp/topdown/frames/frame_00000.png")" -gt 3000 ] && ok || fail "top-down camera: blank frame"
# --version, and the version in every result.
expect_status 0 "--version" -- "$hb" --version
grep -q "^hummingbird [0-9]" "$tmp/out" && ok || fail "--version: $(cat "$tmp/out")"
v=$(sed 's/^hummingbird //; s/ .*//' "$tmp/out")  # The version, without what it was built with.
grep -q "\"version\": \"$v\"" "$tmp/keep/summary.json" && ok || fail "summary.json lacks the version"
grep -q "\"version\": \"$v\"" "$tmp/slowc/compare.json" && ok || fail "compare.json lacks the version"

echo "$passes passed, $fails failed"
[ "$fails" -eq 0 ]
