#!/usr/bin/env bash
# Set up, build, and fly the homework's scene (scenes/hover.yaml) with its LQR controller.
# Extra arguments go to `hummingbird run`, e.g. scripts/run.sh --controller pd_hover.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/build.sh"
cd "$root"
exec ./build/hummingbird run scenes/hover.yaml "$@"
