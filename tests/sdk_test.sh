#!/usr/bin/env bash
# The SDK as a user meets it: install to a prefix, build a shipped plugin's source out of tree with
# find_package(Hummingbird), and fly it. Usage: sdk_test.sh BUILD_DIR SOURCE_DIR
set -eu
build=$1; src=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
mkdir -p "$tmp/my_controller"
cp "$src/plugins/pd_hover.cc" "$tmp/my_controller/my_pd.cc"
cat >"$tmp/my_controller/CMakeLists.txt" <<'CM'
cmake_minimum_required(VERSION 3.22)
project(my_controller CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(Hummingbird REQUIRED)
hummingbird_add_controller(my_pd my_pd.cc)
CM
cmake -S "$tmp/my_controller" -B "$tmp/my_build" -DCMAKE_PREFIX_PATH="$tmp/prefix" >/dev/null
cmake --build "$tmp/my_build" >/dev/null
"$tmp/prefix/bin/hummingbird" run "$src/scenes/hover.yaml" --controller "$tmp/my_build/my_pd.so" \
  --out "$tmp/out" --duration 2 --no-frames --no-movie --no-plots
grep -q '"status": "completed"' "$tmp/out/summary.json"
# The installed hummingbird finds the installed plugins by name.
"$tmp/prefix/bin/hummingbird" plugins | grep -q "^lqr_hover .*$tmp/prefix"
echo "1 passed, 0 failed"
