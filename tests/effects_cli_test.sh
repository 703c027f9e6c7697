#!/bin/bash
# The realism effects from the command line: the homework's hover flight is byte for byte what it
# was before the effects existed (a committed sha256), a windy run writes the commanded and achieved
# spin rates and measured.csv (listed in the manifest), bad effect values exit 2 naming file, line and
# key, and effect keys are sweep axes.
# Usage: effects_cli_test.sh BUILD_DIR SOURCE_DIR
build=$(cd "$1" && pwd); src=$(cd "$2" && pwd)
hb=$build/hummingbird
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
. "$src/tests/cli_lib.sh"

# 1. hover.yaml's state.csv is unchanged by the effects' existence.
expect_status 0 hover -- "$hb" run "$src/scenes/hover.yaml" --out "$tmp/hover" --no-frames --no-movie --no-plots --quiet
(cd "$tmp/hover" && sha256sum -c --quiet "$src/tests/data/hover_state_csv.sha256") && ok \
  || fail "hover state.csv differs from tests/data/hover_state_csv.sha256"
[ ! -e "$tmp/hover/measured.csv" ] && ok || fail "hover wrote a measured.csv without sensors"
head -1 "$tmp/hover/state.csv" | grep -q 'sigma_cmd' && fail "hover has sigma_cmd columns" || ok

# 2. windy: achieved and commanded sigma, measured.csv, both in the manifest.
expect_status 0 windy -- "$hb" run "$src/scenes/windy.yaml" --duration 1 --out "$tmp/windy" --no-frames --no-movie --no-plots --quiet
head -1 "$tmp/windy/state.csv" | grep -q ',ubar4,sigma_cmd1,sigma_cmd2,sigma_cmd3,sigma_cmd4$' && ok \
  || fail "windy state.csv header: $(head -1 "$tmp/windy/state.csv")"
whole_rows windy "$tmp/windy/state.csv"
[ "$(head -1 "$tmp/windy/measured.csv")" = "t,o1,o2,o3,theta1,theta2,theta3,v1,v2,v3,w1,w2,w3" ] && ok \
  || fail "measured.csv header: $(head -1 "$tmp/windy/measured.csv")"
[ "$(wc -l < "$tmp/windy/measured.csv")" -eq 102 ] && ok || fail "measured.csv rows: $(wc -l < "$tmp/windy/measured.csv")"
grep -q '"measured.csv"' "$tmp/windy/.hummingbird-run.json" && ok || fail "measured.csv not in the manifest"
# The achieved sigma at t = 0 is the hover speed, the command beside it differs.
awk -F, 'NR==2 { if ($18 < 350.17 || $18 > 350.19 || $26 == $18) exit 1 }' "$tmp/windy/state.csv" && ok \
  || fail "windy first row: $(sed -n 2p "$tmp/windy/state.csv")"
# A re-run without sensors removes the old measured.csv (the manifest said it was ours).
grep -v -e '^sensors:' -e '^  noise_std:' -e '^  delay_samples:' -e '^  seed: 7' "$src/scenes/windy.yaml" > "$tmp/quiet.yaml"
expect_status 0 quiet -- "$hb" run "$tmp/quiet.yaml" --duration 1 --out "$tmp/windy" --no-frames --no-movie --no-plots --quiet
[ ! -e "$tmp/windy/measured.csv" ] && ok || fail "a stale measured.csv stayed"

# Frames peek at copies of the state: with the rotor speeds as states too, state.csv is the same
# with or without them.
expect_status 0 frames -- "$hb" run "$src/scenes/windy.yaml" --duration 0.5 --out "$tmp/framed" --no-movie --no-plots --quiet
expect_status 0 noframes -- "$hb" run "$src/scenes/windy.yaml" --duration 0.5 --out "$tmp/unframed" --no-frames --no-movie --no-plots --quiet
cmp -s "$tmp/framed/state.csv" "$tmp/unframed/state.csv" && ok || fail "frames changed windy's state.csv"
[ "$(ls "$tmp/framed/frames" | wc -l)" -eq 16 ] && ok || fail "frames: $(ls "$tmp/framed/frames" | wc -l)"
# summary.json records the effects as flown.
grep -q '"time_constant": 0.005' "$tmp/unframed/summary.json" && grep -q '"delay_samples": 1' "$tmp/unframed/summary.json" \
  && ok || fail "summary.json lacks the effects"

# 3. Bad values: exit 2, file:line, key.
bad() {  # NAME YAML KEY PHRASE
  printf '%s\n' "$2" > "$tmp/bad.yaml"
  expect_status 2 "$1" -- "$hb" run "$tmp/bad.yaml" --out "$tmp/bad" --no-frames --no-movie --no-plots --quiet
  expect_message "$1" "bad.yaml:"
  expect_message "$1" "$3"
  expect_message "$1" "$4"
  expect_no_result "$1" "$tmp/bad"
}
bad negative_tau "motors: {time_constant: -0.005}" "motors.time_constant" ">= 0"
bad nan_std "sensors: {noise_std: {v: .nan}}" "sensors.noise_std.v" "finite"
bad fractional_seed "wind: {gusts: {std: [1, 1, 1], seed: 2.5}}" "wind.gusts.seed" "whole number"
bad short_drag "aero: {body_drag: [0.01, 0.01]}" "aero.body_drag" "list of 3"

# 4. Effect keys as sweep axes (applied through the scene schema).
cat > "$tmp/axes.yaml" <<YAML
name: axes
scene: $src/scenes/windy.yaml
vary:
  - {key: motors.time_constant, grid: {from: 0, to: 0.02, count: 2}}
  - {key: "wind.velocity[0]", grid: {from: 0, to: 4, count: 2}}
success: {position: 0.5, angle: 0.2, by: 0.5}
YAML
cp "$src/scenes/windy.yaml" "$tmp/windy1.yaml"; sed -i 's/^  duration: 10$/  duration: 1/' "$tmp/windy1.yaml"
sed -i "s|scene: .*|scene: $tmp/windy1.yaml|" "$tmp/axes.yaml"
expect_status 0 sweep -- "$hb" sweep "$tmp/axes.yaml" --jobs 2 --out "$tmp/axes" --quiet
head -1 "$tmp/axes/results.csv" | grep -q 'motors.time_constant,wind.velocity\[0\]' && ok \
  || fail "results.csv header: $(head -1 "$tmp/axes/results.csv")"
[ "$(grep -c ',completed,' "$tmp/axes/results.csv")" -eq 4 ] && ok || fail "sweep rows: $(cat "$tmp/axes/results.csv")"
printf 'name: badaxis\nscene: %s\nvary:\n  - {key: motors.time_constant, grid: {from: -1, to: 0, count: 2}}\n' "$tmp/windy1.yaml" > "$tmp/badaxis.yaml"
"$hb" sweep "$tmp/badaxis.yaml" --jobs 1 --out "$tmp/badaxis" --quiet >"$tmp/out" 2>"$tmp/err"
grep -q 'rejected' "$tmp/badaxis/results.csv" 2>/dev/null || grep -q 'motors.time_constant' "$tmp/err" && ok \
  || fail "a negative time constant as an axis value was neither rejected nor refused: $(cat "$tmp/err")"

echo "effects_cli: $passes passed, $fails failed"
[ "$fails" -eq 0 ]
