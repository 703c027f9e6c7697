#!/bin/bash
# Paths from the command line: `plugins` prints each plugin's ABI version (a version-1 plugin still
# listed and flown), a circle's state.csv carries the reference in its last columns and summary.json
# its tracking block, the deprecated controller.config.o_des still flies to its point with a warning
# naming the new key, and sweeps take reference keys as axes and a tracking criterion (results.csv's
# tracking_rms column), refusing a criterion that mixes the two kinds.
# Usage: tracking_cli_test.sh BUILD_DIR SOURCE_DIR
build=$(cd "$1" && pwd); src=$(cd "$2" && pwd)
hb=$build/hummingbird
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
. "$src/tests/cli_lib.sh"

# 1. ABI versions.
expect_status 0 plugins -- env HUMMINGBIRD_PLUGIN_PATH="$build/tests/faulty_plugins" "$hb" plugins
grep -Eq '^se3_tracking +abi 2 ' "$tmp/out" && ok || fail "plugins: no 'se3_tracking abi 2': $(cat "$tmp/out")"
grep -Eq '^update_error +abi 1 ' "$tmp/out" && ok || fail "plugins: no 'update_error abi 1': $(cat "$tmp/out")"
expect_status 1 v1_flies -- "$hb" run "$src/scenes/hover.yaml" --controller "$build/tests/faulty_plugins/update_error.so" \
  --out "$tmp/v1" --no-frames --no-movie --no-plots --quiet
expect_message v1_flies "sensor timeout"
[ "$(wc -l < "$tmp/v1/state.csv")" -eq 51 ] && ok || fail "v1 plugin: $(wc -l < "$tmp/v1/state.csv") lines, expected 51"

# 2. The circle's columns and tracking block; hover's header has neither.
expect_status 0 circle -- "$hb" run "$src/scenes/circle.yaml" --out "$tmp/circle" --no-frames --no-movie --no-plots --quiet
head -1 "$tmp/circle/state.csv" | grep -q ',ubar4,o_des1,o_des2,o_des3,v_des1,v_des2,v_des3,yaw_des$' && ok \
  || fail "circle header: $(head -1 "$tmp/circle/state.csv")"
whole_rows circle "$tmp/circle/state.csv"
# Row t = 1.5 s: o_des = (cos(pi/2), sin(pi/2), -1), v_des = (-2 pi / 6, 0, 0) within 1e-12.
awk -F, 'NR==152 { pi = atan2(0, -1); if ($1 != 1.5 || ($26 > 1e-12 || $26 < -1e-12) || $27 - 1 > 1e-12 || 1 - $27 > 1e-12 ||
  $28 != -1 || $29 + 2*pi/6 > 1e-12 || -2*pi/6 - $29 > 1e-12 || $32 != 0) exit 1 }' "$tmp/circle/state.csv" && ok \
  || fail "circle row t = 1.5: $(sed -n 152p "$tmp/circle/state.csv")"
/usr/bin/python3 - "$tmp/circle/summary.json" <<'PY' && ok || fail "circle tracking block"
import json, sys
t = json.load(open(sys.argv[1]))["tracking"]
assert 0 < t["second_half"]["rms_position_error"] < 0.01, t
assert t["whole"]["max_position_error"] >= t["second_half"]["max_position_error"], t
PY
expect_status 0 hover -- "$hb" run "$src/scenes/hover.yaml" --duration 1 --out "$tmp/hover" --no-frames --no-movie --no-plots --quiet
head -1 "$tmp/hover/state.csv" | grep -q 'o_des' && fail "hover has o_des columns" || ok

# 3. The deprecated spelling: the same flight as the reference section, with a warning.
sed 's/^controller:/reference: {hover: {o: [0, 0, -1]}}\ncontroller:/' "$src/scenes/hover.yaml" >"$tmp/new.yaml"
sed 's/^  config: {}/  config: {o_des: [0, 0, -1]}/' "$src/scenes/hover.yaml" >"$tmp/old.yaml"
expect_status 0 new -- "$hb" run "$tmp/new.yaml" --out "$tmp/new" --no-frames --no-movie --no-plots --quiet
expect_status 0 old -- "$hb" run "$tmp/old.yaml" --out "$tmp/old" --no-frames --no-movie --no-plots --quiet
expect_message old "controller.config.o_des"
expect_message old "reference:"
cmp -s "$tmp/new/state.csv" "$tmp/old/state.csv" && ok || fail "o_des and reference.hover.o flew differently"
tail -1 "$tmp/old/state.csv" | awk -F, '{ if ($4 > -0.99 || $4 < -1.01) exit 1 }' && ok || fail "o_des: ended at $(tail -1 "$tmp/old/state.csv")"

# 4. Sweeps: a reference axis and the tracking criterion.
cat >"$tmp/period.yaml" <<YAML
name: period
scene: $src/scenes/circle.yaml
controllers: [se3_tracking, lqr_hover]
vary:
  - key: reference.circle.period
    grid: {from: 4, to: 8, count: 2}
success: {tracking_rms: 0.05, from: 6}
YAML
expect_status 0 sweep -- "$hb" sweep "$tmp/period.yaml" --jobs 2 --out "$tmp/sweep" --quiet
head -1 "$tmp/sweep/results.csv" | grep -q ',saturation_fraction,tracking_rms,integrator_steps$' && ok \
  || fail "results.csv header: $(head -1 "$tmp/sweep/results.csv")"
# se3_tracking's two flights succeed; lqr_hover's lag the circle by 13 and 44 cm RMS, within 10 x the
# criterion: near misses.
[ "$(cut -d, -f2,5,6 "$tmp/sweep/results.csv" | sort | tr '\n' ' ')" = "controller,verdict,success lqr_hover,near_miss,0 lqr_hover,near_miss,0 se3_tracking,success,1 se3_tracking,success,1 " ] && ok \
  || fail "sweep verdicts: $(cat "$tmp/sweep/results.csv")"
sed 's/success: {tracking_rms: 0.05, from: 6}/success: {tracking_rms: 0.05, position: 0.01}/' "$tmp/period.yaml" >"$tmp/mixed.yaml"
expect_status 2 mixed -- "$hb" sweep "$tmp/mixed.yaml" --out "$tmp/mixed" --quiet
expect_message mixed "success.position"
expect_message mixed "not both"
expect_no_result mixed "$tmp/mixed"

echo "tracking_cli: $passes passed, $fails failed"
[ "$fails" -eq 0 ]
