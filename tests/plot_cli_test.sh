#!/bin/bash
# `hummingbird plot` end to end (issue 22): two run folders overlaid on the six figures and the path,
# every picture as PNG and PDF with the folders' labels in the legend; two sweeps' maps side by side on
# one colour scale, every controller's map of a sweep on the same scale, titled with names, symbols
# and units; plot.gp draws the same pictures again; bad input (a folder Hummingbird did not write, one
# without state.csv, runs and sweeps mixed, sweeps that cannot share a picture, a wrong --labels count)
# is one message, exit 2, and no output folder.
# Usage: plot_cli_test.sh BUILD_DIR SOURCE_DIR
build=$(cd "$1" && pwd); src=$(cd "$2" && pwd)
hb=$build/hummingbird
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
. "$src/tests/cli_lib.sh"
if ! command -v gnuplot >/dev/null; then echo "plot_cli: SKIPPED: gnuplot not on PATH"; exit 77; fi

# picture_ok NAME FILE: a whole PNG (ends in IEND) or PDF (starts %PDF-, ends %%EOF) of over 10 kB.
picture_ok() {
  if [ ! -f "$2" ]; then fail "$1: no $2"; return; fi
  case $2 in
    *.png) [ "$(tail -c 8 "$2" | head -c 4)" = IEND ] && ok || fail "$1: $2 is not a whole PNG" ;;
    *.pdf) [ "$(head -c 5 "$2")" = %PDF- ] && tail -c 32 "$2" | grep -q '%%EOF' && ok || fail "$1: $2 is not a whole PDF" ;;
  esac
  [ "$(wc -c <"$2")" -gt 10240 ] && ok || fail "$1: $2 is only $(wc -c <"$2") bytes"
}
quiet_run() { "$hb" run "$@" --no-frames --no-movie --no-plots --quiet >/dev/null 2>"$tmp/err" || fail "run $*: $(cat "$tmp/err")"; }

# 1. Two flights overlaid: hover with lqr_hover and with pd_hover, and the circle (its o_des dashed).
quiet_run "$src/scenes/hover.yaml" --duration 2 --out "$tmp/lqr"
quiet_run "$src/scenes/hover.yaml" --duration 2 --controller pd_hover --out "$tmp/pd"
expect_status 0 overlay -- "$hb" plot "$tmp/lqr" "$tmp/pd" --out "$tmp/ov" --labels "LQR (homework 4),PD"
for f in position orientation velocity angular_velocity input spin_rates path; do
  for ext in png pdf; do
    picture_ok overlay "$tmp/ov/plots/$f.$ext"
    grep -qxF "$tmp/ov/plots/$f.$ext" "$tmp/out" && ok || fail "overlay: stdout lacks $tmp/ov/plots/$f.$ext"
  done
done
[ "$(ls "$tmp/ov/plots" | wc -l)" -eq 14 ] && ok || fail "overlay: plots/ holds $(ls "$tmp/ov/plots")"
# The legend names each flight (the labels given), in the first panel of every figure and the path's.
[ "$(grep -c "title 'LQR (homework 4)'" "$tmp/ov/plot.gp")" -eq 14 ] && ok \
  || fail "overlay: 'LQR (homework 4)' in $(grep -c "title 'LQR (homework 4)'" "$tmp/ov/plot.gp") legends, expected 14"
grep -q "title 'PD'" "$tmp/ov/plot.gp" && ok || fail "overlay: no legend entry PD"
grep -q "set ylabel 'θ_3 roll (deg)'" "$tmp/ov/plot.gp" && ok || fail "overlay: no roll axis in degrees"
grep -q '"label": "PD"' "$tmp/ov/plot.json" && ok || fail "overlay: plot.json lacks the label"
# The data is the flights': the last row of the first flight's block is state.csv's last t and o1.
last=$(tail -1 "$tmp/lqr/state.csv" | cut -d, -f1,2)
awk '/^\$flight1 << EOD/ {on = 1; next} /^EOD/ {on = 0} on {row = $0} END {print row}' "$tmp/ov/plot.gp" \
  | cut -d, -f1,2 | awk -F, -v want="$last" 'BEGIN {split(want, w, ",")} { exit !($1 == w[1] && ($2 - w[2]) ^ 2 < 1e-18) }' \
  && ok || fail "overlay: the datablock's last row is not state.csv's ($last)"
# plot.gp draws the pictures again (in a copy: redrawn pictures are no longer the plot command's).
cp -r "$tmp/ov" "$tmp/ov_copy"
(cd "$tmp/ov_copy" && rm plots/path.png && gnuplot plot.gp 2>"$tmp/gp.err") && [ -s "$tmp/ov_copy/plots/path.png" ] && ok \
  || fail "plot.gp does not draw again: $(cat "$tmp/gp.err")"
# gnuplot loads plot.gp, which it reads buffered, rather than being fed the script on its input,
# which it reads one byte per read(): 700,000 system calls for two 10 s flights' numbers. A gnuplot
# that records its input, then hands it to the real one, is first on PATH.
mkdir -p "$tmp/gpbin"
printf '#!/bin/sh\ntee "%s" | "%s" "$@"\n' "$tmp/gp_input" "$(command -v gnuplot)" >"$tmp/gpbin/gnuplot"
chmod +x "$tmp/gpbin/gnuplot"
expect_status 0 "overlay, input recorded" -- env PATH="$tmp/gpbin:$PATH" "$hb" plot "$tmp/lqr" "$tmp/pd" --out "$tmp/ov_in"
picture_ok "overlay, input recorded" "$tmp/ov_in/plots/path.png"
in_bytes=$(wc -c <"$tmp/gp_input"); gp_bytes=$(wc -c <"$tmp/ov_in/plot.gp")
[ "$in_bytes" -lt 2048 ] && [ "$gp_bytes" -gt 100000 ] && grep -q "^load 'plot.gp'$" "$tmp/gp_input" && ok \
  || fail "gnuplot was fed $in_bytes bytes on its input for a plot.gp of $gp_bytes (expected: load 'plot.gp', under 2 kB)"
# Default labels are the folders' names; a second plot into the folder replaces the first.
expect_status 0 "default labels" -- "$hb" plot "$tmp/lqr" "$tmp/pd" --out "$tmp/ov"
grep -q "title 'lqr'" "$tmp/ov/plot.gp" && grep -q "title 'pd'" "$tmp/ov/plot.gp" && ok || fail "default labels are not the folders' names"

# 2. Refused, exit 2, nothing written.
mkdir -p "$tmp/foreign" && echo notes >"$tmp/foreign/notes.txt"
expect_status 2 foreign -- "$hb" plot "$tmp/lqr" "$tmp/foreign" --out "$tmp/bad"
expect_message foreign "not a folder Hummingbird wrote"
mkdir -p "$tmp/nostate" && cp "$tmp/lqr/summary.json" "$tmp/nostate/"
expect_status 2 "no state.csv" -- "$hb" plot "$tmp/lqr" "$tmp/nostate" --out "$tmp/bad"
expect_message "no state.csv" "nostate/state.csv: no such file"
mkdir -p "$tmp/forged" && cp "$tmp/lqr/state.csv" "$tmp/forged/" && echo '{"status": "completed"}' >"$tmp/forged/summary.json"
expect_status 2 forged -- "$hb" plot "$tmp/forged" --out "$tmp/bad"
expect_message forged "not a Hummingbird summary.json"
expect_status 2 labels -- "$hb" plot "$tmp/lqr" "$tmp/pd" --labels only_one --out "$tmp/bad"
expect_message labels "--labels: 1 label for 2 folders"
expect_status 2 missing -- "$hb" plot "$tmp/lqr" "$tmp/nowhere" --out "$tmp/bad"
expect_message missing "no such folder"
expect_status 2 "a plot's folder" -- "$hb" plot "$tmp/ov" --out "$tmp/bad"
expect_message "a plot's folder" "is a plot's folder; expected a run's folder"
expect_status 2 "into a run" -- "$hb" plot "$tmp/lqr" --out "$tmp/pd"
[ ! -e "$tmp/pd/plots" ] && [ ! -e "$tmp/bad" ] && ok || fail "a refused plot wrote something"

# 3. Sweeps: two controllers over a 3 x 3 grid; their maps on one scale, in the sweep and in plot.
cat >"$tmp/grid.yaml" <<YAML
name: grid
scene: $src/scenes/hover.yaml
controllers: [lqr_hover, pd_hover]
vary:
  - key: initial_state.theta_deg[2]
    grid: {from: -30, to: 30, count: 3}
  - key: initial_state.theta_deg[1]
    grid: {from: -30, to: 30, count: 3}
success: {position: 0.5, angle: 0.2, by: 1.5}
YAML
sed -e 's/name: grid/name: grid_wind/' -e 's/^vary:/plant: {vehicle: {mass_scale: 1.2}}\nvary:/' "$tmp/grid.yaml" >"$tmp/grid2.yaml"
expect_status 0 sweep -- "$hb" sweep "$tmp/grid.yaml" --out "$tmp/grid" --quiet --set simulation.duration=2
expect_status 0 sweep2 -- "$hb" sweep "$tmp/grid2.yaml" --out "$tmp/grid2" --quiet --set simulation.duration=2
for f in roa_lqr_hover roa_pd_hover roa; do
  for ext in png pdf; do picture_ok sweep "$tmp/grid/plots/$f.$ext"; done
done
expect_status 0 "sweep overlay" -- "$hb" plot "$tmp/grid" "$tmp/grid2" --out "$tmp/ovs" --labels "nominal,heavy"
for ext in png pdf; do picture_ok "sweep overlay" "$tmp/ovs/plots/roa.$ext"; done
# One colour scale: every panel of both pictures (2 sweeps x 2 controllers, PNG and PDF) the same cbrange.
ranges=$(grep -o 'set cbrange \[[^]]*\]' "$tmp/ovs/plot.gp" | sort | uniq -c)
[ "$(echo "$ranges" | wc -l)" -eq 1 ] && [ "$(echo "$ranges" | awk '{print $1}')" -eq 8 ] && ok \
  || fail "sweep overlay: cbranges $ranges, expected one, 8 times"
grep -q "set xlabel 'initial roll θ_{3} (deg)'" "$tmp/ovs/plot.gp" && grep -q "set ylabel 'initial pitch θ_{2} (deg)'" "$tmp/ovs/plot.gp" \
  && ok || fail "sweep overlay: axes lack the quantities' names, symbols and units"
grep -q '"heavy: pd_hover' "$tmp/ovs/plot.gp" && ok || fail "sweep overlay: no panel 'heavy: pd_hover'"
grep -q 'diverged: beyond the limits\|far: missed the criterion' "$tmp/ovs/plot.gp" && ok || fail "sweep overlay: the legend does not say what a shade means"
# Runs and sweeps do not mix; a 2-axis grid does not share a picture with a 1-axis sweep.
expect_status 2 mixed -- "$hb" plot "$tmp/grid" "$tmp/lqr" --out "$tmp/bad"
expect_message mixed "expected folders of one kind"
sed -e 's/name: grid/name: line/' -e '/theta_deg\[1\]/,+1d' "$tmp/grid.yaml" >"$tmp/line.yaml"
expect_status 0 line -- "$hb" sweep "$tmp/line.yaml" --out "$tmp/line" --quiet --set simulation.duration=2
for f in sweep_lqr_hover sweep; do for ext in png pdf; do picture_ok line "$tmp/line/plots/$f.$ext"; done; done
expect_status 2 "grid and line" -- "$hb" plot "$tmp/grid" "$tmp/line" --out "$tmp/bad"
expect_message "grid and line" "not both"
expect_status 0 "line alone" -- "$hb" plot "$tmp/line" --out "$tmp/ovl"
for ext in png pdf; do picture_ok "line alone" "$tmp/ovl/plots/sweep.$ext"; done
[ ! -e "$tmp/bad" ] && ok || fail "a refused plot wrote $tmp/bad"

# 4. A folder read back runs nothing: a label or a controller's name with backquotes (gnuplot runs
# `...` inside double quotes), and a results.csv edited to end its datablock and run a command.
expect_status 0 "backquoted label" -- "$hb" plot "$tmp/line" --out "$tmp/ovq" --labels 'x`touch '"$tmp"'/ran1`y'
[ ! -e "$tmp/ran1" ] && [ ! -e "$tmp/ovq/ran1" ] && ok || fail "a label's backquotes ran a command"
grep -qF 'x\140touch' "$tmp/ovq/plot.gp" && ok || fail "the label is not in plot.gp with its backquote escaped"
cp -r "$tmp/line" "$tmp/edited"
/usr/bin/python3 - "$tmp/edited/sweep.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
j["sweep"]["controllers"][0]["name"] = "lqr`touch ran2`"
json.dump(j, open(sys.argv[1], "w"))
PY
printf 'EOD\nsystem("touch %s/ran3")\n$junk << EOD\n' "$tmp" >>"$tmp/edited/results.csv"
(cd "$tmp" && "$hb" plot "$tmp/edited" --out "$tmp/ove" >/dev/null 2>"$tmp/err"); rc=$?
[ "$rc" -le 1 ] && [ ! -e "$tmp/ran2" ] && [ ! -e "$tmp/ove/ran2" ] && [ ! -e "$tmp/ran3" ] && ok \
  || fail "an edited sweep folder ran a command (exit $rc): $(ls "$tmp" | grep ran) $(cat "$tmp/err")"

# A gnuplot that leaves a picture out: exit 1, the picture named, the previous whole plot kept.
before=$(tree_sum "$tmp/ov")
printf '#!/bin/sh\n"%s" "$@"; rm -f plots/path.png; exit 0\n' "$(command -v gnuplot)" >"$tmp/gpbin/gnuplot"
expect_status 1 "a picture left out" -- env PATH="$tmp/gpbin:$PATH" "$hb" plot "$tmp/lqr" "$tmp/pd" --out "$tmp/ov"
expect_message "a picture left out" "gnuplot did not draw '$tmp/ov/plots/path.png'"
expect_message "a picture left out" "gnuplot drew 13 of the 14 pictures; '$tmp/ov' is as before"
[ "$(tree_sum "$tmp/ov")" = "$before" ] && ok || fail "a plot short of a picture replaced the previous one"

# 5. compare's warnings name the output folder the user asked for, never its staging folder.
mkdir -p "$tmp/failbin" && printf '#!/bin/sh\nexit 1\n' >"$tmp/failbin/gnuplot" && chmod +x "$tmp/failbin/gnuplot"
expect_status 0 "compare, gnuplot failing" -- env PATH="$tmp/failbin:$PATH" "$hb" compare "$src/scenes/hover.yaml" \
  --set simulation.duration=1 --out "$tmp/cmp"
expect_message "compare, gnuplot failing" "gnuplot did not draw '$tmp/cmp/plots/compare_errors.png'"
grep -q 'partial' "$tmp/err" && fail "compare named its staging folder: $(cat "$tmp/err")" || ok

echo "plot_cli: $passes passed, $fails failed"
[ "$fails" -eq 0 ]
