#!/usr/bin/env bash
# What every result records of how it was computed, and what a sweep refuses to mix:
# - summary.json (run, and a sweep's flights/<i>/), compare.json and sweep.json name the BLAS, LAPACK
#   and Simbody files the process loaded (as ldd resolves them, also with LD_LIBRARY_PATH), how the
#   designs reach LAPACK, and the sha256 of every plugin (and a sweep's sweep file and base scene);
# - `sweep --resume` refuses (exit 2, one message naming what differs, the folder as it was) when the
#   sweep file, the base scene, a plugin's bytes or the program version differ from the run it would
#   continue, both from a finished run's sweep.json and from a killed run's journal; another BLAS is a
#   warning; the same for every MPI rank against rank 0, with every rank exiting 2.
# Usage: provenance_cli_test.sh BUILD_DIR SOURCE_DIR
set -u
build=$(readlink -f "$1"); src=$2
hb="$build/hummingbird"
tmp=$(mktemp -d)
tmp=$(readlink -f "$tmp")
trap 'rm -rf "$tmp"' EXIT
. "$src/tests/cli_lib.sh"

# json FILE EXPR: a value of a JSON file (d is the document).
json() { /usr/bin/python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))' "$1" "$2"; }
# expect_eq NAME GOT WANT
expect_eq() { [ "$2" = "$3" ] && ok || fail "$1: got '$2', expected '$3'"; }
# loaded PATTERN [VAR=VALUE...]: the real file ldd resolves for the first library matching PATTERN.
loaded() { env "${@:2}" ldd "$hb" | awk -v p="$1" '$1 ~ p {print $3; exit}' | xargs -r readlink -f; }
# loaded_all PATTERN [VAR=VALUE...]: every library matching PATTERN, as real files in load order,
# joined by ", " (as summary.json names them: OpenBLAS's libblas.so.3 brings its libopenblas too).
loaded_all() {
  env "${@:2}" ldd "$hb" | awk -v p="$1" '$1 ~ p {print $3}' | xargs -r readlink -f | awk '!seen[$0]++' |
    paste -sd, | sed 's/,/, /g'
}
blas_now=$(loaded_all '^libblas|^libopenblas')
sha() { sha256sum "$1" | cut -c1-64; }
version=$("$hb" --version | awk '{print $2}')

# A copy of the system's BLAS under another name: the same numbers, another numeric environment.
mkdir -p "$tmp/blas"
cp -L "$(loaded '^libblas')" "$tmp/blas/libblas.so.3"
# Another lqr_hover.so: the same plugin with one byte more, so it loads and names itself lqr_hover.
mkdir -p "$tmp/other"
cp "$build/plugins/lqr_hover.so" "$tmp/other/lqr_hover.so"
printf '\0' >>"$tmp/other/lqr_hover.so"
# Another version of the program: this one with the last character of its version changed.
mkdir -p "$tmp/bin"
other_version="${version%?}$([ "${version: -1}" = x ] && echo y || echo x)"
/usr/bin/python3 - "$hb" "$tmp/bin/hummingbird" "$version" "$other_version" <<'PY'
import sys, os
data = open(sys.argv[1], 'rb').read()
assert sys.argv[3].encode() in data
open(sys.argv[2], 'wb').write(data.replace(sys.argv[3].encode(), sys.argv[4].encode()))
os.chmod(sys.argv[2], 0o755)
PY
hb_other=(env HUMMINGBIRD_PLUGIN_PATH="$build/plugins" "$tmp/bin/hummingbird")
[ "$("${hb_other[@]}" --version | awk '{print $2}')" = "$other_version" ] && ok || fail "the patched program's version"

# --- run and compare record the numeric environment and the plugin's bytes ----------------------------
printf 'name: short\nsimulation: {duration: 0.5, dt: 0.01}\ncontroller: {plugin: lqr_hover}\n' >"$tmp/short.yaml"
expect_status 0 "run" -- "$hb" run "$tmp/short.yaml" --no-frames --no-movie --no-plots --quiet --out "$tmp/run"
s="$tmp/run/summary.json"
expect_eq "run: plugin sha256" "$(json "$s" 'd["provenance"]["plugins"][0]["sha256"]')" "$(sha "$build/plugins/lqr_hover.so")"
expect_eq "run: plugin path" "$(json "$s" 'd["provenance"]["plugins"][0]["path"]')" "$build/plugins/lqr_hover.so"
expect_eq "run: BLAS" "$(json "$s" 'd["provenance"]["numeric_environment"]["blas"]')" "$blas_now"
expect_eq "run: LAPACK" "$(json "$s" 'd["provenance"]["numeric_environment"]["lapack"]')" "$(loaded_all '^liblapack|^libopenblas')"
expect_eq "run: Simbody" "$(json "$s" 'd["provenance"]["numeric_environment"]["simbody"]["library"]')" \
  "$(loaded '^libSimTKsimbody')"
expect_eq "run: version" "$(json "$s" 'd["provenance"]["version"]')" "$version"
# The designs are "linked statically" exactly when the plugin does not load SLICOT at run time.
designs=$(ldd "$build/plugins/lqr_hover.so" | grep -q libslicot && echo "system LAPACK" || echo "linked statically")
expect_eq "run: designs" "$(json "$s" 'd["provenance"]["numeric_environment"]["designs"]')" "$designs"
expect_status 0 "run, BLAS forced" -- env LD_LIBRARY_PATH="$tmp/blas" "$hb" run "$tmp/short.yaml" --no-frames \
  --no-movie --no-plots --quiet --out "$tmp/run_blas"
expect_eq "run, BLAS forced" "$(json "$tmp/run_blas/summary.json" 'd["provenance"]["numeric_environment"]["blas"]')" \
  "$(loaded_all '^libblas|^libopenblas' LD_LIBRARY_PATH="$tmp/blas")"
cmp -s "$tmp/run/state.csv" "$tmp/run_blas/state.csv" && ok || fail "the same BLAS bytes gave another state.csv"
for alt in openblas-pthread blas; do  # Debian's alternatives, where installed.
  d=/usr/lib/x86_64-linux-gnu/$alt
  [ -e "$d/libblas.so.3" ] || continue
  expect_status 0 "run, $alt" -- env LD_LIBRARY_PATH="$d" "$hb" run "$tmp/short.yaml" --no-frames --no-movie \
    --no-plots --quiet --out "$tmp/run_$alt"
  # The alternative's libblas.so.3 first (OpenBLAS's adds its libopenblas after it).
  got=$(json "$tmp/run_$alt/summary.json" 'd["provenance"]["numeric_environment"]["blas"]')
  expect_eq "run, $alt" "${got%%, *}" "$(readlink -f "$d/libblas.so.3")"
done
expect_status 0 "compare" -- "$hb" compare "$tmp/short.yaml" --no-plots --out "$tmp/cmp"
c="$tmp/cmp/compare.json"
expect_eq "compare: plugin sha256" "$(json "$c" 'd["provenance"]["plugins"][0]["sha256"]')" "$(sha "$build/plugins/lqr_hover.so")"
expect_eq "compare: BLAS" "$(json "$c" 'd["provenance"]["numeric_environment"]["blas"]')" "$blas_now"

# --- A sweep records its inputs and plugins; each kept flight its own plugin -------------------------
printf 'name: base\nsimulation: {duration: 8, dt: 0.01}\n' >"$tmp/base.yaml"
cat >"$tmp/grid.yaml" <<'YAML'
name: grid
scene: base.yaml
controllers: [lqr_hover, pd_hover]
vary:
  - key: initial_state.theta_deg[1]
    grid: {from: -30, to: 30, count: 4}
YAML
expect_status 0 "sweep" -- "$hb" sweep "$tmp/grid.yaml" --jobs 2 --out "$tmp/sw" --quiet --keep all
j="$tmp/sw/sweep.json"
expect_eq "sweep: sweep file sha256" "$(json "$j" 'd["provenance"]["inputs"][0]["sha256"]')" "$(sha "$tmp/grid.yaml")"
expect_eq "sweep: base scene sha256" "$(json "$j" 'd["provenance"]["inputs"][1]["sha256"]')" "$(sha "$tmp/base.yaml")"
expect_eq "sweep: plugins" "$(json "$j" '[(p["controller"], p["sha256"]) for p in d["provenance"]["plugins"]]')" \
  "[('lqr_hover', '$(sha "$build/plugins/lqr_hover.so")'), ('pd_hover', '$(sha "$build/plugins/pd_hover.so")')]"
expect_eq "sweep: BLAS" "$(json "$j" 'd["provenance"]["numeric_environment"]["blas"]')" "$blas_now"
expect_eq "sweep: flight 5's plugin" \
  "$(json "$tmp/sw/flights/5/summary.json" '[p["controller"] for p in d["provenance"]["plugins"]]')" "['pd_hover']"
cp -r "$tmp/sw" "$tmp/sw_done"  # Uninterrupted results to compare resumed ones with.

# --- --resume of a finished run: each kind of difference refused, named, the folder as it was ----------
# refused NAME MESSAGE -- command...: exit 2, one line naming MESSAGE, $tmp/sw untouched.
refused() {
  local name=$1 message=$2 before; shift 3
  before=$(tree_sum "$tmp/sw")
  expect_status 2 "$name" -- "$@" && expect_message "$name" "$message"
  [ "$(wc -l <"$tmp/err")" -eq 1 ] && ok || fail "$name: expected one message: $(cat "$tmp/err")"
  [ "$(tree_sum "$tmp/sw")" = "$before" ] && ok || fail "$name: the output folder changed"
}
cp "$tmp/grid.yaml" "$tmp/grid.orig"; cp "$tmp/base.yaml" "$tmp/base.orig"
printf '# an edit\n' >>"$tmp/grid.yaml"
refused "resume, sweep file edited" "the sweep file differs: $tmp/grid.yaml when the run started (sha256 " -- \
  "$hb" sweep "$tmp/grid.yaml" --out "$tmp/sw" --quiet --resume
cp "$tmp/grid.orig" "$tmp/grid.yaml"; printf '# an edit\n' >>"$tmp/base.yaml"
refused "resume, base scene edited" "the base scene differs: $tmp/base.yaml when the run started" -- \
  "$hb" sweep "$tmp/grid.yaml" --out "$tmp/sw" --quiet --resume
cp "$tmp/base.orig" "$tmp/base.yaml"
refused "resume, another lqr_hover.so" "the plugin of controller 'lqr_hover' differs: $build/plugins/lqr_hover.so when the run started (sha256 $(sha "$build/plugins/lqr_hover.so" | cut -c1-12)), $tmp/other/lqr_hover.so now (sha256 $(sha "$tmp/other/lqr_hover.so" | cut -c1-12))" -- \
  env HUMMINGBIRD_PLUGIN_PATH="$tmp/other" "$hb" sweep "$tmp/grid.yaml" --out "$tmp/sw" --quiet --resume
refused "resume, another version" "the program version: $version when the run started, $other_version now" -- \
  "${hb_other[@]}" sweep "$tmp/grid.yaml" --out "$tmp/sw" --quiet --resume
# The other plugin does load (it is refused for its bytes, not as a bad file).
expect_status 0 "the other lqr_hover.so flies" -- "$hb" run "$tmp/short.yaml" --controller "$tmp/other/lqr_hover.so" \
  --no-frames --no-movie --no-plots --quiet --out "$tmp/run_other"
# Another BLAS is a warning, named, also in sweep.json.
expect_status 0 "resume, another BLAS" -- env LD_LIBRARY_PATH="$tmp/blas" "$hb" sweep "$tmp/grid.yaml" --out "$tmp/sw" \
  --quiet --resume --keep all
expect_message "resume, another BLAS" "were flown with another numeric environment: BLAS $blas_now when the run started, $(loaded_all '^libblas|^libopenblas' LD_LIBRARY_PATH="$tmp/blas") now"
grep -qF "another numeric environment: BLAS" "$tmp/sw/sweep.json" && ok || fail "resume, another BLAS: not in sweep.json's warnings"
cmp -s "$tmp/sw/results.csv" "$tmp/sw_done/results.csv" && ok || fail "resume, another BLAS: results changed"

# --- --resume of a killed run: what its journal recorded at the start is checked the same way ----------
"$hb" sweep "$tmp/grid.yaml" --jobs 1 --out "$tmp/kill" --quiet --keep all >/dev/null 2>&1 &
pid=$!
journal_rows() { cat "$tmp"/.kill.partial-*/journal.csv 2>/dev/null | tail -n +3 | wc -l; }
for _ in $(seq 400); do [ "$(journal_rows)" -ge 2 ] && break; sleep 0.02; done
kill -KILL $pid; wait $pid 2>/dev/null
kept=$(journal_rows)
if [ "$kept" -ge 2 ] && [ "$kept" -lt 8 ]; then
  ok
  killed() {  # NAME MESSAGE -- command...: refused; the dead run's folder is kept for a later resume.
    local name=$1 message=$2; shift 3
    expect_status 2 "$name" -- "$@" && expect_message "$name" "$message"
    expect_message "$name" "the journal of a killed run"
    [ "$(journal_rows)" -eq "$kept" ] && ok || fail "$name: the killed run's journal is gone"
    [ ! -e "$tmp/kill/results.csv" ] && ok || fail "$name: left a result"
  }
  killed "killed, another lqr_hover.so" "the plugin of controller 'lqr_hover' differs" -- \
    env HUMMINGBIRD_PLUGIN_PATH="$tmp/other" "$hb" sweep "$tmp/grid.yaml" --out "$tmp/kill" --quiet --resume
  killed "killed, another version" "the program version: $version when the run started, $other_version now" -- \
    "${hb_other[@]}" sweep "$tmp/grid.yaml" --out "$tmp/kill" --quiet --resume
  printf '# an edit\n' >>"$tmp/grid.yaml"
  killed "killed, sweep file edited" "the sweep file differs" -- "$hb" sweep "$tmp/grid.yaml" --out "$tmp/kill" --quiet --resume
  cp "$tmp/grid.orig" "$tmp/grid.yaml"; printf '# an edit\n' >>"$tmp/base.yaml"
  killed "killed, base scene edited" "the base scene differs" -- "$hb" sweep "$tmp/grid.yaml" --out "$tmp/kill" --quiet --resume
  cp "$tmp/base.orig" "$tmp/base.yaml"
  expect_status 0 "killed, resumed" -- "$hb" sweep "$tmp/grid.yaml" --out "$tmp/kill" --quiet --resume --keep all
  grep -q "\"resumed\": $kept," "$tmp/kill/sweep.json" && ok || fail "killed, resumed: resumed is not $kept"
  cmp -s "$tmp/kill/results.csv" "$tmp/sw_done/results.csv" && ok || fail "killed, resumed: results differ"
else
  fail "SIGKILL: the journal holds $kept rows, expected some but not all"
fi

# --- MPI: every rank flies rank 0's bytes, or every rank exits 2 ---------------------------------------
if command -v mpirun >/dev/null && "$hb" --version | grep -q "MPI"; then
  mpi=(env "ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0" mpirun --allow-run-as-root --oversubscribe)
  # Each rank's exit status, one line per rank.
  printf '#!/bin/sh\n"$@"\ns=$?\necho "exit $s" >>"%s/ranks"\nexit $s\n' "$tmp" >"$tmp/rank.sh"
  chmod +x "$tmp/rank.sh"
  sed 's/count: 4}/count: 3}/' "$tmp/grid.yaml" >"$tmp/grid2.yaml"
  mkdir -p "$tmp/b"; cp "$tmp/grid.yaml" "$tmp/b/grid.yaml"
  printf 'name: base\nsimulation: {duration: 8.5, dt: 0.01}\n' >"$tmp/b/base.yaml"
  # ranks NAME MESSAGE -- RANK1-COMMAND...: rank 0 flies grid.yaml, rank 1 the command; each rank exits 2
  # (mpirun told not to end the job at the first non-zero exit, so every rank's own status is seen).
  ranks() {
    local name=$1 message=$2; shift 3
    rm -f "$tmp/ranks"
    "${mpi[@]}" --mca orte_abort_on_non_zero_status 0 -n 1 "$tmp/rank.sh" "$hb" sweep "$tmp/grid.yaml" --out "$tmp/mpi" \
      --quiet : -n 1 "$tmp/rank.sh" "$@" --out "$tmp/mpi" --quiet >"$tmp/out" 2>"$tmp/err"
    expect_message "$name" "rank 1 would fly other input than rank 0: $message"
    [ "$(grep -c 'would fly other input' "$tmp/err")" -eq 1 ] && ok || fail "$name: expected one message: $(cat "$tmp/err")"
    [ "$(sort "$tmp/ranks" 2>/dev/null | tr '\n' ' ')" = "exit 2 exit 2 " ] && ok || fail "$name: ranks exited $(cat "$tmp/ranks" 2>/dev/null)"
    [ ! -e "$tmp/mpi" ] && ok || fail "$name: left an output folder"
  }
  # The found case as a user types it: mpirun itself exits 2.
  expect_status 2 "mpirun, two grids" -- "${mpi[@]}" -n 1 "$hb" sweep "$tmp/grid.yaml" --out "$tmp/mpi" --quiet \
    : -n 1 "$hb" sweep "$tmp/grid2.yaml" --out "$tmp/mpi" --quiet
  [ ! -e "$tmp/mpi" ] && ok || fail "mpirun, two grids: left an output folder"
  ranks "mpi, two grids" "the sweep file differs: $tmp/grid.yaml on rank 0" -- "$hb" sweep "$tmp/grid2.yaml"
  ranks "mpi, two base scenes" "the base scene differs: $tmp/base.yaml on rank 0" -- "$hb" sweep "$tmp/b/grid.yaml"
  ranks "mpi, another lqr_hover.so" "the plugin of controller 'lqr_hover' differs" -- \
    env HUMMINGBIRD_PLUGIN_PATH="$tmp/other" "$hb" sweep "$tmp/grid.yaml"
  ranks "mpi, another version" "the program version: $version on rank 0, $other_version on rank 1" -- \
    "${hb_other[@]}" sweep "$tmp/grid.yaml"
  # Another BLAS on rank 1: a warning naming it; the results are those of one process.
  expect_status 0 "mpi, another BLAS" -- "${mpi[@]}" -n 1 "$hb" sweep "$tmp/grid.yaml" --out "$tmp/mpi" --quiet \
    : -n 1 env LD_LIBRARY_PATH="$tmp/blas" "$hb" sweep "$tmp/grid.yaml" --out "$tmp/mpi" --quiet
  expect_message "mpi, another BLAS" "rank 1 flies with another numeric environment than rank 0: BLAS $blas_now on rank 0, $(loaded_all '^libblas|^libopenblas' LD_LIBRARY_PATH="$tmp/blas") on rank 1"
  cmp -s "$tmp/mpi/results.csv" "$tmp/sw_done/results.csv" && ok || fail "mpi, another BLAS: results differ"
else
  echo "SKIPPED: MPI checks (no mpirun on PATH, or hummingbird built without MPI)"
fi

echo "provenance_cli: $passes passed, $fails failed"
[ "$fails" -eq 0 ]
