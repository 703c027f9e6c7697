#!/usr/bin/env bash
# Installs the Debian 12 packages Hummingbird builds and runs with, if any is missing, and builds
# Simbody 3.7 as Release once per machine. Idempotent and quiet when everything is present; needs
# root (or sudo) only when it installs. Each package and why it is here is listed in
# docs/dependencies.md.
#
# Simbody: Debian's libsimbody-dev is built without NDEBUG (its checks compiled in), which makes
# every flight about twice as slow. This script therefore builds the same Simbody 3.7 from Debian's
# own source package (apt-get source, Debian's patches applied) as Release (-O3, NDEBUG) into a
# cache outside the clone, shared by every clone on the machine:
#   ${HB_CACHE_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/hummingbird}/simbody-<package version>-<compiler>
# keyed by libsimbody-dev's version and the compiler, so a new clone (CI's too) reuses it and a new
# compiler or Simbody gets its own. A plain `cmake -S . -B build` finds it there by itself (and
# compiles with NDEBUG to match it); without it CMake uses Debian's package and says so.
#   scripts/setup.sh --debian-simbody   skips that build, on purpose (Debian's package is then used).
#   scripts/setup.sh --test             also installs what only the tests need: OpenBLAS (libopenblas0),
#     so that tests/blas_test.sh can fly under both the reference BLAS/LAPACK and OpenBLAS and compare
#     the bytes. Debian then selects OpenBLAS for libblas.so.3 and liblapack.so.3 (as installing octave
#     does), so the rest of the suite runs under it too; Hummingbird's results do not depend on the
#     choice. It also installs SciPy and pytest for the Python module's example and test suite, and
#     octave-control for the Octave example. (liboctave-dev, installed always, brings octave and
#     OpenBLAS with it.)
set -euo pipefail
release_simbody=1
test_packages=0
for arg in "$@"; do
  case "$arg" in
    --release-simbody) ;;  # the default now; accepted so older instructions still work
    --debian-simbody) release_simbody=0 ;;
    --test) test_packages=1 ;;
    *) echo "setup: unknown option '$arg' (expected --test or --debian-simbody)" >&2; exit 2 ;;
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
  nettle-dev                         # SHA-256 of inputs and plugins for provenance (GNU Nettle)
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


# --- Simbody 3.7 Release from Debian's source package, into the user's cache --------------------
version=$(dpkg-query -W -f='${Version}' libsimbody-dev)
cxx=${CXX:-c++}
if "$cxx" --version 2>/dev/null | grep -qi clang; then compiler="clang-$("$cxx" -dumpversion)"
else compiler="gcc-$("$cxx" -dumpfullversion)"; fi
cache=${HB_CACHE_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/hummingbird}
prefix="$cache/simbody-$version-$compiler"
[ -f "$prefix/hummingbird-build.txt" ] && exit 0
mkdir -p "$cache"
# One build at a time per cache (two clones set up at once): the second waits, then finds it done.
exec 9>"$cache/.lock"
flock 9
[ -f "$prefix/hummingbird-build.txt" ] && exit 0
start=$(date +%s)
work="$cache/build-simbody-$version-$compiler"
rm -rf "$work" "$prefix"
mkdir -p "$work/src"
# apt-get source needs a deb-src entry for Debian's main archive; add one when none answers.
if [ -z "$(cd "$work/src" && apt-get source --print-uris "simbody=$version" 2>/dev/null | grep -m1 "simbody_")" ]; then
  echo "setup: adding a deb-src entry for Debian's sources (/etc/apt/sources.list.d/hummingbird-deb-src.sources)" >&2
  codename=$(. /etc/os-release && echo "$VERSION_CODENAME")
  printf 'Types: deb-src\nURIs: http://deb.debian.org/debian\nSuites: %s\nComponents: main\nSigned-By: /usr/share/keyrings/debian-archive-keyring.gpg\n' \
    "$codename" | $SUDO tee /etc/apt/sources.list.d/hummingbird-deb-src.sources >/dev/null
  $SUDO apt-get -o DPkg::Lock::Timeout=600 update -qq
fi
dpkg-query -W -f='${Status}' dpkg-dev 2>/dev/null | grep -q "install ok installed" ||
  $SUDO apt-get -o DPkg::Lock::Timeout=600 install -y -qq --no-install-recommends dpkg-dev >/dev/null
echo "setup: fetching Debian's simbody $version source package (apt-get source simbody=$version)" >&2
(cd "$work/src" && apt-get source -qq "simbody=$version" >/dev/null 2>&1)
tree=$(ls -d "$work"/src/simbody-3.7*/ | head -1)
echo "setup: building Simbody 3.7 Release (-O3, NDEBUG) once for this machine, into $prefix (about 4 minutes on 2 quiet cores)" >&2
log="$cache/simbody-$version-$compiler.log"
# hummingbird-build.txt is written last, and CMake and this script take the folder only with it:
# an interrupted build is never taken for a finished one.
if ! { cmake -S "$tree" -B "$work/build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER="$cxx" \
         -DCMAKE_INSTALL_PREFIX="$prefix" -DCMAKE_INSTALL_LIBDIR=lib -DBUILD_TESTING=OFF \
         -DBUILD_EXAMPLES=OFF -DBUILD_VISUALIZER=OFF -DINSTALL_DOCS=OFF \
         -DSIMBODY_VISUALIZER_INSTALL_DIR="$prefix/libexec/simbody" &&
       cmake --build "$work/build" -j"$(nproc)" &&
       cmake --install "$work/build"; } >"$log" 2>&1; then
  tail -40 "$log" >&2
  echo "setup: the Simbody build failed; all of it is in $log. scripts/setup.sh --debian-simbody skips it (slower flights)" >&2
  exit 1
fi
printf 'Simbody 3.7 Release (-O3, NDEBUG) from Debian source package simbody %s, compiler %s, built %s in %d s by scripts/setup.sh\n' \
  "$version" "$compiler" "$(date -u +%FT%TZ)" $(( $(date +%s) - start )) >"$prefix/hummingbird-build.txt"
rm -rf "$work"
echo "setup: Simbody 3.7 Release installed in $prefix in $(( ($(date +%s) - start) / 60 )) min $(( ($(date +%s) - start) % 60 )) s" >&2
