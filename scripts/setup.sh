#!/usr/bin/env bash
# Installs the Debian 12 packages Hummingbird builds and runs with, if any is missing.
# Idempotent and quiet when everything is present; needs root (or sudo) only when it installs.
# Each package and why it is here is listed in README.md ("Dependencies").
set -euo pipefail

packages=(
  build-essential cmake pkg-config   # toolchain
  libsimbody-dev                     # multibody dynamics (the simulation)
  libeigen3-dev                      # linear algebra, AutoDiff, matrix exponential (analysis)
  libyaml-cpp-dev                    # scene files, with line/column marks for errors
  nlohmann-json3-dev                 # summary.json, plugin config, --json output
  libcli11-dev                       # command line
  libelf-dev                         # reads a plugin's ELF symbol table before loading it (elfutils)
  libboost-dev                       # Boost.Odeint for the hand-derived reference model
  libslicot-dev liblapack-dev libblas-dev gfortran   # SB02OD, the Riccati solver behind dlqr
  libgtest-dev libbenchmark-dev      # tests, benchmarks
  libosmesa6-dev libpng-dev libstb-dev   # headless rendering, PNG frames, overlay font
  gnuplot-nox ffmpeg                 # plots, movie
  libopenmpi-dev openmpi-bin         # sweeps across machines: mpirun / srun ranks
  valgrind                           # the Simbody heap-safety test
  clang-14 libclang-rt-14-dev        # the libFuzzer scene fuzzer (and LeakSanitizer's runtime)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "setup: installing ${missing[*]}" >&2
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
# Another apt-get (an unattended upgrade, a second terminal) may hold the dpkg lock: wait for it,
# up to 10 minutes, instead of failing at once.
$SUDO apt-get -o DPkg::Lock::Timeout=600 update -qq
$SUDO apt-get -o DPkg::Lock::Timeout=600 install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
