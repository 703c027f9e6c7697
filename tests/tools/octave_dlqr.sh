#!/usr/bin/env bash
# Development aid, not a dependency: recompute tests/data/hover_Kd_octave.txt with Octave's dlqr
# (apt-get install octave octave-control) from the matrices `hummingbird analyze --json` prints.
# Usage: tests/tools/octave_dlqr.sh [BUILD_DIR]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$root/build}
json=$("$build/hummingbird" analyze "$root/scenes/hover.yaml" --json)
mat() { # JSON matrix (list of rows) -> Octave literal, via jq-free sed.
  echo "$json" | tr -d '\n ' | sed -n "s/.*\"$1\":\[\(\[[^]]*\]\(,\[[^]]*\]\)*\)\].*/\1/p" |
    sed 's/\],\[/;/g; s/^\[/[/; s/\]$/]/; s/,/ /g'
}
out=$root/tests/data/hover_Kd_octave.txt
{
  echo "# Kd = dlqr(Ad, Bd, Qd, Rd) for scenes/hover.yaml (default lqr_hover settings, dt = 0.01, forward Euler),"
  echo "# computed by $(octave --version | head -1) with the control package from the matrices of"
  echo "# 'hummingbird analyze scenes/hover.yaml --json'; regenerate with tests/tools/octave_dlqr.sh."
  echo "# 4 rows of 12, row-major."
  octave --no-gui -q --eval "pkg load control; K = dlqr($(mat Ad), $(mat Bd), $(mat Qd), $(mat Rd)); \
    for r = 1:4, printf('%.17g ', K(r,:)); printf('\n'); end" 2>/dev/null
} > "$out.new"
mv "$out.new" "$out"
echo "wrote $out"
