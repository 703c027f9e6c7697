#!/usr/bin/env bash
# The same bits whichever BLAS/LAPACK Debian selects: the hover and windy flights, lqr_hover's Kd
# (analyze --json) and a small sweep, flown once with the reference BLAS/LAPACK forced by
# LD_LIBRARY_PATH and once with OpenBLAS forced, compared byte for byte with each other and with the
# committed hashes (tests/data/blas_invariant.sha256). Each process is checked to have loaded the
# library it was meant to (its summary.json records what it mapped), so the comparison cannot pass
# by flying the same library twice. scripts/test.sh installs libopenblas0 so that both exist.
# Usage: blas_test.sh BUILD_DIR SOURCE_DIR
set -u
build=$(cd "$1" && pwd); src=$(cd "$2" && pwd)
hb=$build/hummingbird
tmp=$(mktemp -d); trap '[ -n "${HB_KEEP_TMP:-}" ] || rm -rf "$tmp"' EXIT
. "$src/tests/cli_lib.sh"
lib=$blas_lib
blas_dirs_present || exit 1

# A sweep of 8 short flights over tilt and mass, so the plant changes and the design does not.
cat >"$tmp/small.yaml" <<YAML
name: small
scene: $src/scenes/hover.yaml
vary:
  - key: initial_state.theta_deg[2]
    grid: {from: -40, to: 40, count: 4}
  - key: plant.vehicle.mass
    grid: {from: 0.45, to: 0.55, count: 2}
success: {position: 0.05, angle: 0.05, by: 1.5}
YAML

fly() {  # NAME: every flight of the test with that BLAS forced, into $tmp/NAME
  local name=$1 out=$tmp/$1
  export LD_LIBRARY_PATH=$(blas_path "$name")
  expect_status 0 "$name hover" -- "$hb" run "$src/scenes/hover.yaml" --out "$out/hover" --no-frames --no-movie --no-plots --quiet
  expect_status 0 "$name windy" -- "$hb" run "$src/scenes/windy.yaml" --out "$out/windy" --no-frames --no-movie --no-plots --quiet
  expect_status 0 "$name sweep" -- "$hb" sweep "$tmp/small.yaml" --jobs 2 --out "$out/sweep" --keep none --quiet
  "$hb" analyze "$src/scenes/hover.yaml" --json >"$out/analyze.json" 2>"$tmp/err" || fail "$name analyze: $(cat "$tmp/err")"
  # Which libblas.so.3 the dynamic loader picks with this LD_LIBRARY_PATH, seen by the loader itself.
  LD_TRACE_LOADED_OBJECTS=1 "$hb" >"$out/ldd" 2>&1
  unset LD_LIBRARY_PATH
}
fly reference
fly openblas
# What each process recorded: the shared BLAS it mapped (the one forced), and that its LAPACK and
# BLAS calls, Simbody's among them, went to the program's own reference copies all the same.
env_of() { /usr/bin/python3 -c 'import json,sys; n=json.load(open(sys.argv[1]))["provenance"]["numeric_environment"]; print(n["blas"], n["lapack_calls"], n["blas_calls"], n["designs"], sep="|")' "$1"; }
case "$(env_of "$tmp/reference/hover/summary.json")" in
  "$lib/blas/libblas.so.3"*"|linked statically|linked statically|linked statically") ok ;;
  *) fail "reference: summary.json records $(env_of "$tmp/reference/hover/summary.json")" ;;
esac
case "$(env_of "$tmp/openblas/hover/summary.json")" in
  "$lib/openblas-pthread/"*"|linked statically|linked statically|linked statically") ok ;;
  *) fail "openblas: summary.json records $(env_of "$tmp/openblas/hover/summary.json")" ;;
esac
grep -q "$lib/blas/libblas.so.3" "$tmp/reference/ldd" && ok || fail "reference: loader did not pick the reference BLAS: $(grep blas "$tmp/reference/ldd")"
grep -q "$lib/openblas-pthread/libblas.so.3" "$tmp/openblas/ldd" && ok || fail "openblas: loader did not pick OpenBLAS: $(grep blas "$tmp/openblas/ldd")"

# analyze --json prints every double in shortest round-trip form: Kd, the DARE residual and the
# closed-loop eigenvalues among them.
grep -q '"Kd"' "$tmp/reference/analyze.json" && ok || fail "analyze --json has no Kd"
for f in analyze.json hover/state.csv windy/state.csv windy/measured.csv sweep/results.csv; do
  cmp -s "$tmp/reference/$f" "$tmp/openblas/$f" && ok || fail "$f differs between the reference BLAS and OpenBLAS"
done
# The committed bits (the baseline later work keeps), checked on the reference run.
(cd "$tmp/reference" && sha256sum -c --quiet "$src/tests/data/blas_invariant.sha256") && ok ||
  fail "the flights differ from tests/data/blas_invariant.sha256"

# The comparison can fail: a flight with another Qd gives other bytes (so cmp is not comparing
# two empty or constant files).
sed -e 's/^name: hover/name: otherq/' -e 's/^  config: {}/  config: {R: [1, 1, 1, 1]}/' "$src/scenes/hover.yaml" >"$tmp/otherq.yaml"
"$hb" run "$tmp/otherq.yaml" --out "$tmp/otherq" --no-frames --no-movie --no-plots --quiet >/dev/null 2>&1
cmp -s "$tmp/otherq/state.csv" "$tmp/reference/hover/state.csv" && fail "a different Q flew the same bytes" || ok

echo "blas: $passes passed, $fails failed"
[ "$fails" -eq 0 ]
