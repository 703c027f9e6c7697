#!/bin/bash
# --set KEY=VALUE from the command line: a flight with --set is the flight of the edited file, byte for
# byte in state.csv (an element of theta_deg, the duration, a whole controller.config.Q list); two
# --set of one value, a bad key (with the nearest key suggested), a bad value and a missing '=' are
# exit 2 naming --set and the key, with nothing written; summary.json, compare.json, analyze --json
# and sweep.json record the overrides; a sweep's --set edits the base scene (results.csv equal to a
# sweep of the edited scene), a --set of a value an axis varies is refused, and --resume with another
# --set is refused. Without --set the hover state.csv keeps its recorded sha256. Then the shell
# completion (commands, options, scene keys after --set) and the man page.
# Usage: set_cli_test.sh BUILD_DIR SOURCE_DIR
build=$(cd "$1" && pwd); src=$(cd "$2" && pwd)
hb=$build/hummingbird
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
. "$src/tests/cli_lib.sh"
quiet=(--no-frames --no-movie --no-plots --quiet)

# 1. --set equals editing the file. 10 deg as the scene reader makes radians of it: 10 * (pi / 180).
rad=$(/usr/bin/python3 -c 'import math; print(repr(10 * (math.pi / 180)))')
sed -e "s/0.523598775598299/$rad/" -e 's/duration: 10,/duration: 2,/' "$src/scenes/hover.yaml" >"$tmp/edited.yaml"
grep -q "theta: \[-0.785398163397448, $rad, 0.261799387799149\]" "$tmp/edited.yaml" && ok || fail "the edit of the copy did not take"
expect_status 0 set_theta -- "$hb" run "$src/scenes/hover.yaml" --set 'initial_state.theta_deg[1]=10' \
  --set simulation.duration=2 --out "$tmp/set" "${quiet[@]}"
expect_status 0 edited -- "$hb" run "$tmp/edited.yaml" --out "$tmp/edited" "${quiet[@]}"
cmp -s "$tmp/set/state.csv" "$tmp/edited/state.csv" && ok || fail "--set theta_deg[1]=10, duration=2 differs from the edited file"
[ "$(wc -l < "$tmp/set/state.csv")" -eq 202 ] && ok || fail "--set duration=2: $(wc -l < "$tmp/set/state.csv") lines, expected 202"
# The comparison can fail: another angle gives another state.csv.
expect_status 0 set_other -- "$hb" run "$src/scenes/hover.yaml" --set 'initial_state.theta_deg[1]=11' \
  --set simulation.duration=2 --out "$tmp/other" "${quiet[@]}"
cmp -s "$tmp/other/state.csv" "$tmp/edited/state.csv" && fail "theta_deg[1]=11 flew as 10" || ok
/usr/bin/python3 - "$tmp/set/summary.json" "$tmp/edited/summary.json" <<'PY' && ok || fail "summary.json overrides"
import json, sys
s, e = (json.load(open(p)) for p in sys.argv[1:])
assert s["overrides"] == [{"key": "initial_state.theta_deg[1]", "value": "10"},
                          {"key": "simulation.duration", "value": "2"}], s["overrides"]
assert e["overrides"] == [], e["overrides"]
assert s["simulation"]["duration"] == 2 and s["initial_state"]["theta"][1] == 10 * (3.141592653589793 / 180)
PY
# A whole list as a YAML flow value: lqr_hover's Q diagonal.
q='[10, 10, 10, 1, 1, 1, 1, 1, 1, 1, 1, 1]'
sed -e 's/duration: 10,/duration: 2,/' -e "s/  config: {}/  config: {Q: $q}/" "$src/scenes/hover.yaml" >"$tmp/q.yaml"
expect_status 0 set_q -- "$hb" run "$src/scenes/hover.yaml" --set "controller.config.Q=$q" --set simulation.duration=2 \
  --out "$tmp/setq" "${quiet[@]}"
expect_status 0 edited_q -- "$hb" run "$tmp/q.yaml" --out "$tmp/editq" "${quiet[@]}"
cmp -s "$tmp/setq/state.csv" "$tmp/editq/state.csv" && ok || fail "--set controller.config.Q differs from the edited file"
cmp -s "$tmp/setq/state.csv" "$tmp/set/state.csv" && fail "--set controller.config.Q changed nothing" || ok
expect_status 0 analyze_q -- "$hb" analyze "$src/scenes/hover.yaml" --set "controller.config.Q=$q" --json
cp "$tmp/out" "$tmp/analyze_set.json"
expect_status 0 analyze_edited -- "$hb" analyze "$tmp/q.yaml" --json
cp "$tmp/out" "$tmp/analyze_edited.json"
expect_status 0 analyze_plain -- "$hb" analyze "$src/scenes/hover.yaml" --json
/usr/bin/python3 - "$tmp/analyze_set.json" "$tmp/analyze_edited.json" "$tmp/out" <<'PY' && ok || fail "analyze --json --set: Kd or overrides"
import json, sys
s, e, p = (json.load(open(f)) for f in sys.argv[1:])
assert s["overrides"] == [{"key": "controller.config.Q", "value": "[10, 10, 10, 1, 1, 1, 1, 1, 1, 1, 1, 1]"}], s
assert "overrides" not in e and "overrides" not in p  # analyze.json of a file as it is: as before.
assert s["Kd"] == e["Kd"] and s["Kd"] != p["Kd"], (s["Kd"][0][:3], p["Kd"][0][:3])
PY
expect_status 0 compare_set -- "$hb" compare "$src/scenes/hover.yaml" --set simulation.duration=1 --out "$tmp/cmp" --no-plots
/usr/bin/python3 -c 'import json, sys; j = json.load(open(sys.argv[1])); assert j["overrides"] == [{"key": "simulation.duration", "value": "1"}], j' \
  "$tmp/cmp/compare.json" && ok || fail "compare.json overrides"
# Without --set the hover flight keeps its recorded hash.
expect_status 0 hover -- "$hb" run "$src/scenes/hover.yaml" --out "$tmp/hover" "${quiet[@]}"
(cd "$tmp/hover" && sha256sum -c --quiet "$src/tests/data/hover_state_csv.sha256") && ok || fail "hover state.csv hash changed"

# 2. Refusals: exit 2, the option and the key named, nothing written.
refused() {  # NAME TEXT ARGS...: exit 2, stderr has '--set: ' and TEXT, no result in $tmp/bad.
  local name=$1 text=$2; shift 2
  expect_status 2 "$name" -- "$hb" "$@" && { expect_message "$name" "--set: "; expect_message "$name" "$text"; }
  expect_no_result "$name" "$tmp/bad"
}
refused duplicate "initial_state.theta_deg[1]: sets the same scene value as --set initial_state.theta[1]=0.1 (both mean initial_state.theta[1])" \
  run "$src/scenes/hover.yaml" --set 'initial_state.theta[1]=0.1' --set 'initial_state.theta_deg[1]=3' --out "$tmp/bad"
refused duplicate_same "simulation.duration: sets the same scene value as --set simulation.duration=2" \
  run "$src/scenes/hover.yaml" --set simulation.duration=2 --set simulation.duration=3 --out "$tmp/bad"
refused part "initial_state.o[1]: and --set initial_state.o=[0,0,0] set parts of one scene value" \
  run "$src/scenes/hover.yaml" --set 'initial_state.o=[0,0,0]' --set 'initial_state.o[1]=3' --out "$tmp/bad"
refused unknown_key "simulation.durtion: '2' is refused by the scene $src/scenes/hover.yaml: unknown key 'durtion' (did you mean 'duration'?)" \
  run "$src/scenes/hover.yaml" --set simulation.durtion=2 --out "$tmp/bad"
refused unknown_section "simulaton: unknown key 'simulaton' (did you mean 'simulation'?)" \
  run "$src/scenes/hover.yaml" --set simulaton.duration=2 --out "$tmp/bad"
refused bad_value "simulation.duration: 'abc' is refused by the scene $src/scenes/hover.yaml: expected a finite number, got 'abc'" \
  run "$src/scenes/hover.yaml" --set simulation.duration=abc --out "$tmp/bad"
refused short_list "initial_state.o: '[1,2]' is refused by the scene $src/scenes/hover.yaml: expected a list of 3 numbers" \
  run "$src/scenes/hover.yaml" --set 'initial_state.o=[1,2]' --out "$tmp/bad"
refused degrees "initial_state.theta_deg[1]: expected a number of degrees, got 'abc'" \
  run "$src/scenes/hover.yaml" --set 'initial_state.theta_deg[1]=abc' --out "$tmp/bad"
refused no_equals "simulation.duration: expected KEY=VALUE (e.g. --set simulation.duration=2), got no '='" \
  run "$src/scenes/hover.yaml" --set simulation.duration --out "$tmp/bad"
refused no_value "simulation.duration: no value after '='" run "$src/scenes/hover.yaml" --set simulation.duration= --out "$tmp/bad"
refused not_yaml "controller.config.Q: '[1,2' is not a YAML value" \
  run "$src/scenes/hover.yaml" --set 'controller.config.Q=[1,2' --out "$tmp/bad"
refused bad_path "initial_state.o[x]: 'initial_state.o[x]' is not a key path" \
  run "$src/scenes/hover.yaml" --set 'initial_state.o[x]=1' --out "$tmp/bad"
refused plugin_config "controller.config.Q: controller 'lqr_hover'" \
  run "$src/scenes/hover.yaml" --set 'controller.config.Q=[1, 2]' --out "$tmp/bad"
refused plugin "controller.plugin: controller plugin 'no_such_plugin' not found" \
  run "$src/scenes/hover.yaml" --set controller.plugin=no_such_plugin --out "$tmp/bad"
refused analyze_key "vehicle.mas: '1' is refused by the scene $src/scenes/hover.yaml: unknown key 'mas' (did you mean 'mass'?)" \
  analyze "$src/scenes/hover.yaml" --set vehicle.mas=1
refused compare_key "simulation.dtt: '1' is refused" compare "$src/scenes/hover.yaml" --set simulation.dtt=1 --out "$tmp/bad"

# 3. Sweeps: --set on the base scene equals a sweep of the edited scene; axes and --resume.
sed 's/duration: 10,/duration: 2,/' "$src/scenes/hover.yaml" >"$tmp/short.yaml"
sed "s|scene: ../scenes/hover.yaml|scene: $tmp/short.yaml|" "$src/sweeps/tiny.yaml" >"$tmp/tiny_short.yaml"
expect_status 0 sweep_set -- "$hb" sweep "$src/sweeps/tiny.yaml" --set simulation.duration=2 --out "$tmp/sw" --quiet --keep none
expect_status 0 sweep_edited -- "$hb" sweep "$tmp/tiny_short.yaml" --out "$tmp/swe" --quiet --keep none
cmp -s "$tmp/sw/results.csv" "$tmp/swe/results.csv" && ok || fail "sweep --set duration=2 differs from the edited base scene"
[ "$(wc -l < "$tmp/sw/results.csv")" -eq 10 ] && ok || fail "sweep --set: $(wc -l < "$tmp/sw/results.csv") lines, expected 10"
expect_status 0 sweep_plain -- "$hb" sweep "$src/sweeps/tiny.yaml" --out "$tmp/swp" --quiet --keep none
cmp -s "$tmp/sw/results.csv" "$tmp/swp/results.csv" && fail "sweep --set duration=2 flew the 10 s scene" || ok
/usr/bin/python3 -c 'import json, sys; j = json.load(open(sys.argv[1])); assert j["overrides"] == [{"key": "simulation.duration", "value": "2"}], j["overrides"]' \
  "$tmp/sw/sweep.json" && ok || fail "sweep.json overrides"
expect_status 2 resume_other_set -- "$hb" sweep "$src/sweeps/tiny.yaml" --set simulation.duration=3 --out "$tmp/sw" --resume --quiet
expect_message resume_other_set "the --set overrides differs"
expect_status 2 resume_no_set -- "$hb" sweep "$src/sweeps/tiny.yaml" --out "$tmp/sw" --resume --quiet
expect_message resume_no_set "--set overrides only when the run started"
expect_status 0 resume_same_set -- "$hb" sweep "$src/sweeps/tiny.yaml" --set simulation.duration=2 --out "$tmp/sw" --resume --quiet
grep -q "0 flown" "$tmp/out" && ok || fail "resume with the same --set flew again: $(cat "$tmp/out")"
expect_status 2 sweep_axis -- "$hb" sweep "$src/sweeps/tiny.yaml" --set 'initial_state.theta[1]=0.1' --out "$tmp/bad" --quiet
expect_message sweep_axis "vary[1].key: 'initial_state.theta_deg[1]' varies the scene value --set initial_state.theta[1]=0.1 sets"
expect_status 2 sweep_controllers -- "$hb" sweep "$src/sweeps/roa_tilt.yaml" --set controller.plugin=pd_hover --out "$tmp/bad" --quiet
expect_message sweep_controllers "--set: controller.plugin: the sweep file"
expect_status 2 sweep_bad_key -- "$hb" sweep "$src/sweeps/tiny.yaml" --set vehicle.kf=1e-5 --out "$tmp/bad" --quiet
expect_message sweep_bad_key "--set: vehicle.kf: '1e-5' is refused by the scene"
expect_message sweep_bad_key "(did you mean 'kF'?)"
[ -e "$tmp/bad" ] && fail "a refused sweep left $tmp/bad" || ok

# 4. Shell completion and the man page (generated at build time from the help text).
. "$src/tests/set_cli_completion.sh"

echo "set_cli: $passes passed, $fails failed"
[ "$fails" -eq 0 ]
