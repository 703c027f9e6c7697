#!/usr/bin/env bash
# Installs the Debian 12 packages Hummingbird builds and runs with, if any is missing.
# Idempotent and quiet when everything is present; needs root (or sudo) only when it installs.
# Each package and why it is here is listed in docs/dependencies.md.
#
# scripts/setup.sh --release-simbody additionally builds Simbody 3.7 from Debian's own source package
# (apt-get source simbody, with Debian's patches) as an optimized Release build (-O3, NDEBUG) into
# .deps/simbody-3.7-release, for large sweeps; `scripts/build.sh --release-simbody` then builds the
# project against it in build-fast/. The default build stays on Debian's libsimbody-dev.
#
# scripts/setup.sh --test also installs what only the tests need: OpenBLAS (libopenblas0), so that
# tests/blas_test.sh can fly under both the reference BLAS/LAPACK and OpenBLAS and compare the bytes.
# Debian then selects OpenBLAS for libblas.so.3 and liblapack.so.3 (as installing octave does), so
# the rest of the suite runs under it too; Hummingbird's results do not depend on the choice. It also
# installs SciPy and pytest for the Python module's example and test suite, and octave-control for the
# Octave example. (liboctave-dev, installed always, brings octave and OpenBLAS with it.)
set -euo pipefail
release_simbody=0
test_packages=0
for arg in "$@"; do
  case "$arg" in
    --release-simbody) release_simbody=1 ;;
    --test) test_packages=1 ;;
    *) echo "setup: unknown option '$arg' (expected --release-simbody or --test)" >&2; exit 2 ;;
  esac
done
root=$(cd "$(dirname "$0")/.." && pwd)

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
  pybind11-dev                       # the Python module's bindings (import hummingbird)
  python3-dev                        # Python's headers, for building that module
  python3-numpy                      # the module's arrays (Flight.x, Analysis.Kd, ...)
  liboctave-dev                      # mkoctfile, for the Octave functions (brings octave, and OpenBLAS)
)
[ "$test_packages" -eq 1 ] && packages+=(libopenblas0)   # tests/blas_test.sh: the second BLAS
[ "$test_packages" -eq 1 ] && packages+=(python3-scipy)  # examples/python/homework4.py: SciPy's DARE solver
[ "$test_packages" -eq 1 ] && packages+=(python3-pytest) # the Python module's test suite (tests/python)
[ "$test_packages" -eq 1 ] && packages+=(octave-control) # examples/octave/homework4.m: dlqr

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  # Another apt-get (an unattended upgrade, a second terminal) may hold the dpkg lock: wait for it,
  # up to 10 minutes, instead of failing at once.
  $SUDO apt-get -o DPkg::Lock::Timeout=600 update -qq
  $SUDO apt-get -o DPkg::Lock::Timeout=600 install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
[ "$release_simbody" -eq 1 ] || exit 0

# --- Simbody 3.7 Release from Debian's source package ----------------------------------------------
prefix="$root/.deps/simbody-3.7-release"
if [ -f "$prefix/lib/cmake/simbody/SimbodyConfig.cmake" ] || [ -f "$prefix/lib/x86_64-linux-gnu/cmake/simbody/SimbodyConfig.cmake" ]; then
  echo "setup: Simbody 3.7 Release is in $prefix" >&2
  exit 0
fi
start=$(date +%s)
src="$root/.deps/src"
mkdir -p "$src"
# apt-get source needs a deb-src entry for Debian's main archive; add one when none answers.
if ! (cd "$src" && apt-get source --print-uris simbody >/dev/null 2>&1) ||
   [ -z "$(cd "$src" && apt-get source --print-uris simbody 2>/dev/null | grep -m1 "simbody_")" ]; then
  echo "setup: adding a deb-src entry for Debian's sources (/etc/apt/sources.list.d/hummingbird-deb-src.sources)" >&2
  codename=$(. /etc/os-release && echo "$VERSION_CODENAME")
  printf 'Types: deb-src\nURIs: http://deb.debian.org/debian\nSuites: %s\nComponents: main\nSigned-By: /usr/share/keyrings/debian-archive-keyring.gpg\n' \
    "$codename" | $SUDO tee /etc/apt/sources.list.d/hummingbird-deb-src.sources >/dev/null
  $SUDO apt-get -o DPkg::Lock::Timeout=600 update -qq
fi
dpkg-query -W -f='${Status}' dpkg-dev 2>/dev/null | grep -q "install ok installed" ||
  $SUDO apt-get -o DPkg::Lock::Timeout=600 install -y -qq --no-install-recommends dpkg-dev >/dev/null
if ! ls -d "$src"/simbody-3.7* >/dev/null 2>&1; then
  echo "setup: fetching Debian's simbody source package (apt-get source simbody)" >&2
  (cd "$src" && apt-get source -qq simbody >/dev/null 2>&1)
fi
tree=$(ls -d "$src"/simbody-3.7*/ | head -1)
echo "setup: building Simbody 3.7 Release (-O3, NDEBUG) from $tree into $prefix; about 25 minutes on 2 cores" >&2
log="$root/.deps/simbody-build.log"
if ! { cmake -S "$tree" -B "$root/.deps/simbody-build" -DCMAKE_BUILD_TYPE=Release \
         -DCMAKE_INSTALL_PREFIX="$prefix" -DCMAKE_INSTALL_LIBDIR=lib -DBUILD_TESTING=OFF \
         -DBUILD_EXAMPLES=OFF -DBUILD_VISUALIZER=OFF -DINSTALL_DOCS=OFF \
         -DSIMBODY_VISUALIZER_INSTALL_DIR="$prefix/libexec/simbody" &&
       cmake --build "$root/.deps/simbody-build" -j"$(nproc)" &&
       cmake --install "$root/.deps/simbody-build"; } >"$log" 2>&1; then
  tail -40 "$log" >&2
  echo "setup: the Simbody build failed; all of it is in $log" >&2
  exit 1
fi
echo "setup: Simbody 3.7 Release installed in $prefix in $(( ($(date +%s) - start) / 60 )) min" >&2
