#!/usr/bin/env bash
# The baseline later work keeps: every shipped sweep (sweeps/*.yaml) flown whole, its results.csv
# compared with the sha256 committed in tests/data/shipped_sweeps.sha256. results.csv has no wall
# times and is byte-identical for any --jobs, rank count or resume, and (the designs linking the
# reference BLAS/LAPACK statically) whichever BLAS the machine selects, so a changed hash is a
# changed result: re-baseline only on purpose, saying why in the commit.
# Usage: shipped_sweeps_test.sh BUILD_DIR SOURCE_DIR
set -u
build=$(cd "$1" && pwd); src=$(cd "$2" && pwd)
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
. "$src/tests/cli_lib.sh"
for f in "$src"/sweeps/*.yaml; do
  n=$(basename "$f" .yaml)
  grep -q " $n/results.csv\$" "$src/tests/data/shipped_sweeps.sha256" || { fail "$n: no hash committed"; continue; }
  expect_status 0 "$n" -- "$build/hummingbird" sweep "$f" --jobs 2 --keep none --out "$tmp/$n" --quiet || continue
done
(cd "$tmp" && sha256sum -c "$src/tests/data/shipped_sweeps.sha256") >"$tmp/check" 2>&1 && ok ||
  fail "results.csv differs from tests/data/shipped_sweeps.sha256: $(grep -v ': OK$' "$tmp/check")"
echo "shipped_sweeps: $passes passed, $fails failed"
[ "$fails" -eq 0 ]
