#!/usr/bin/env bash
# docs/controllers.md's "Writing a controller", end to end, as a user meets it: install to a prefix, put its bin
# on PATH, build a shipped plugin's source out of tree with find_package(Hummingbird), and fly it
# from an empty folder with the installed scenes. Usage: sdk_test.sh BUILD_DIR SOURCE_DIR
set -eu
build=$1; src=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
export PATH="$tmp/prefix/bin:$PATH"   # The guide's PATH step.
mkdir -p "$tmp/my_controller"
cp "$src/plugins/pd_hover.cc" "$tmp/my_controller/my_controller.cc"
cat >"$tmp/my_controller/CMakeLists.txt" <<'CM'
cmake_minimum_required(VERSION 3.22)
project(my_controller CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(Hummingbird REQUIRED)
hummingbird_add_controller(my_controller my_controller.cc)
CM
cd "$tmp/my_controller"
cmake -S . -B build -DCMAKE_PREFIX_PATH="$tmp/prefix" >/dev/null
cmake --build build >/dev/null
# The guide's own command, from the plugin's folder: no scenes/ here, so the installed one is used.
[ ! -e scenes ]
hummingbird run scenes/hover.yaml --controller build/my_controller.so --duration 2 --no-frames --no-movie \
  --no-plots --quiet 2>"$tmp/err"
grep -q "using the installed scene $tmp/prefix/share/hummingbird/scenes/hover.yaml" "$tmp/err"
# A controller other than the scene's gets its own default folder.
grep -q '"status": "completed"' output/hover-pd_hover/summary.json
hummingbird compare scenes/hover.yaml --controller build/my_controller.so --no-plots >/dev/null 2>&1
hummingbird analyze scenes/hover.yaml >/dev/null 2>&1
# The installed hummingbird finds the installed plugins by name.
hummingbird plugins | grep -q "^lqr_hover .*$tmp/prefix"
# The installed Python and Octave modules, in a prefix other than the configured one, find the
# installed scenes and plugins from their own files (host/home.h's installed_prefix), from an empty
# folder. Each is there only when it was built (not in a sanitizer build).
cd "$(mktemp -d "$tmp/empty.XXXXXX")"
py_package=$(find "$tmp/prefix" -path '*/hummingbird/__init__.py' -print -quit)
if [ -n "$py_package" ] && [ -x /usr/bin/python3 ]; then
  PYTHONPATH=$(dirname "$(dirname "$py_package")") /usr/bin/python3 -c '
import hummingbird as hb
f = hb.fly("scenes/hover.yaml", duration=1.0)
assert f.controller == "lqr_hover" and f.outcome == "completed", f
f = hb.fly("scenes/hover.yaml", controller="pd_hover", duration=1.0)
assert f.controller == "pd_hover" and f.outcome == "completed", f'
fi
octave_dir=$(find "$tmp/prefix" -name '__hummingbird__.mex' -printf '%h\n' -quit)
if [ -n "$octave_dir" ] && command -v octave-cli >/dev/null; then
  octave-cli --no-gui -q --eval "addpath('$octave_dir'); r = hummingbird_fly('scenes/hover.yaml', 'pd_hover', 1);
    if ~strcmp(r.outcome, 'completed') || ~strcmp(r.controller, 'pd_hover'), exit(1), end" 2>"$tmp/octave.err" \
    || { cat "$tmp/octave.err" >&2; exit 1; }
fi
echo "1 passed, 0 failed"
