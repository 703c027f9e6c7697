# Hummingbird: a Simbody simulator of the AscTec Hummingbird quadrotor of AE483 Homework 2.
# Modules, dependencies pointing one way: core (Eigen maths) <- model (Simbody) <- host (plugins)
# <- app (the `hummingbird` command). Controller plugins build against the SDK only.
cmake_minimum_required(VERSION 3.22)
project(Hummingbird VERSION 0.2.0 LANGUAGES C CXX Fortran)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# RUNPATH: every binary gets the same one in the build tree and installed (the folders of the shared
# libraries it links that are outside the system's, such as Open MPI's), so CMake never rewrites it at
# install time and never pads the build's with an empty entry (":"), which glibc takes for the working
# folder: a libslicot.so.0 there would run inside `hummingbird`. tests/elf_test.sh checks it.
set(CMAKE_BUILD_WITH_INSTALL_RPATH ON)
set(CMAKE_INSTALL_RPATH_USE_LINK_PATH ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Debian's Simbody 3.7 changes StateImpl's layout with NDEBUG and corrupts the heap when its headers
# are compiled with it (see docs/reliability.md, "Known pitfalls"). Release therefore optimizes without defining NDEBUG.
set(CMAKE_CXX_FLAGS_RELEASE "-O2" CACHE STRING "Release flags (no NDEBUG: Simbody 3.7 ABI)" FORCE)
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g" CACHE STRING "RelWithDebInfo flags (no NDEBUG)" FORCE)
set(CMAKE_C_FLAGS_RELEASE "-O2" CACHE STRING "" FORCE)
# Which Simbody: the Release build (-O3, NDEBUG) that scripts/setup.sh makes once per machine in the
# user's cache, when it is there, else Debian's package (built without NDEBUG), with a notice.
# HB_SIMBODY=release insists on the first, =debian chooses the second on purpose.
set(HB_SIMBODY auto CACHE STRING "Simbody to build against: auto, release (the cache's) or debian")
set_property(CACHE HB_SIMBODY PROPERTY STRINGS auto release debian)
include(cmake/simbody_choice.cmake)
hb_choose_simbody()
# The other side of the NDEBUG rule: against a Release Simbody, whose StateImpl has the NDEBUG
# layout, every file is compiled with NDEBUG.
if(HB_SIMBODY_IS_RELEASE)
  add_compile_definitions(NDEBUG)
endif()

option(HB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HB_FUZZ "Build only the libFuzzer scene target (needs clang)" OFF)
if(HB_FUZZ)
  set(HB_SANITIZE ON)
endif()
# GCC's -fsanitize=undefined leaves out float-cast-overflow (a double out of an integer's range
# converted to it, e.g. std::lround(1e300)): added, with integer-divide-by-zero, so that overflow on
# user numbers fails the sanitizer suite and the fuzzer (which builds with these flags too).
if(HB_SANITIZE)
  set(HB_SANITIZERS address,undefined,float-cast-overflow,integer-divide-by-zero)
  add_compile_options(-fsanitize=${HB_SANITIZERS} -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined,float-cast-overflow,integer-divide-by-zero)
  add_link_options(-fsanitize=${HB_SANITIZERS})
endif()

find_package(Simbody REQUIRED PATHS "${HB_SIMBODY_CONFIG_DIR}" NO_DEFAULT_PATH)
# Simbody's imported targets name the shared libblas.so and liblapack.so as their link interface.
# Dropped here, so that nothing on a link line defines a BLAS or LAPACK routine before the static
# reference archives do (see hb_simbody in src/); libSimTKmath.so still names liblapack.so.3 itself,
# so the loader maps it, and nothing calls it.
foreach(t SimTKcommon SimTKmath SimTKsimbody)
  if(NOT TARGET ${t})
    continue()
  endif()
  foreach(p IMPORTED_LINK_INTERFACE_LIBRARIES_NONE IMPORTED_LINK_INTERFACE_LIBRARIES_RELEASE
            IMPORTED_LINK_INTERFACE_LIBRARIES_RELWITHDEBINFO IMPORTED_LINK_INTERFACE_LIBRARIES INTERFACE_LINK_LIBRARIES)
    get_target_property(libs ${t} ${p})
    if(libs)
      list(FILTER libs EXCLUDE REGEX "/lib(blas|lapack)\\.so$")
      set_property(TARGET ${t} PROPERTY ${p} "${libs}")
    endif()
  endforeach()
endforeach()
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Boost 1.74 REQUIRED)
# The controller designs (dlqr: SLICOT's SB02OD over LAPACK and BLAS) link Debian's reference
# SLICOT, LAPACK and BLAS statically, from the reference folders themselves (not the
# update-alternatives links), and keep those symbols to themselves (--exclude-libs, see hb_core).
# So Kd and every flight are the same bits whichever libblas.so.3 / liblapack.so.3 the machine
# selects: installing octave switches both to OpenBLAS, which changed Kd in the 14th digit.
set(HB_LIBDIR /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE})
find_library(HB_SLICOT_STATIC NAMES libslicot.a HINTS ${HB_LIBDIR} REQUIRED)
find_library(HB_LAPACK_STATIC NAMES liblapack.a HINTS ${HB_LIBDIR}/lapack NO_DEFAULT_PATH REQUIRED)
find_library(HB_BLAS_STATIC NAMES libblas.a HINTS ${HB_LIBDIR}/blas NO_DEFAULT_PATH REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)
# Open MPI (Debian's libopenmpi-dev) spreads a sweep over the ranks of `mpirun` or `srun`. Optional:
# without it `hummingbird sweep` runs as one process; -DHB_MPI=OFF builds without it on purpose.
option(HB_MPI "Build hummingbird sweep with MPI when it is found" ON)
if(HB_MPI)
  find_package(MPI COMPONENTS C)
endif()
if(MPI_C_FOUND)
  message(STATUS "Hummingbird: sweeps run across MPI ranks (${MPI_C_LIBRARY_VERSION_STRING})")
else()
  message(STATUS "Hummingbird: no MPI; sweeps run in one process")
endif()
find_path(STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED)

# The version every summary.json and compare.json records: the project's, and the commit when built
# from a git clone (so two results can be told apart by the build that made them).
set(HB_VERSION_STRING "${PROJECT_VERSION}")
find_package(Git QUIET)
if(GIT_FOUND AND EXISTS "${PROJECT_SOURCE_DIR}/.git")
  execute_process(COMMAND "${GIT_EXECUTABLE}" -C "${PROJECT_SOURCE_DIR}" rev-parse --short=12 HEAD
    OUTPUT_VARIABLE HB_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(HB_GIT_COMMIT)
    set(HB_VERSION_STRING "${PROJECT_VERSION}+g${HB_GIT_COMMIT}")
  endif()
endif()

# Warnings as errors on our own targets only.
set(HB_WARNINGS -Wall -Wextra -Werror -Wno-unused-parameter)
# Under -fsanitize GCC 12 reports -Wmaybe-uninitialized inside libstdc++'s own std::regex and
# std::function (false positives GCC documents for sanitizer builds): kept as warnings there.
if(HB_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND HB_WARNINGS -Wno-error=maybe-uninitialized)
endif()
# Debian's hardening (what dpkg-buildflags gives every package) on everything built here: stack
# protector, fortified libc calls (they need optimization: not in a Debug build), control-flow
# protection, full RELRO with immediate binding. Not with the sanitizers or the fuzzer, whose
# interceptors _FORTIFY_SOURCE's checked calls would bypass. tests/elf_test.sh checks the result.
if(NOT HB_SANITIZE)
  add_compile_options("$<$<COMPILE_LANGUAGE:C,CXX>:-fstack-protector-strong;-fcf-protection>"
    "$<$<AND:$<COMPILE_LANGUAGE:C,CXX>,$<NOT:$<CONFIG:Debug>>>:-D_FORTIFY_SOURCE=2>")
  add_link_options(LINKER:-z,relro,-z,now)
endif()

include(GNUInstallDirs)
enable_testing()

if(HB_FUZZ)
  # Only the fuzzer is built from this tree (`--target scene_fuzzer`): the scene loader and core maths.
  add_subdirectory(src)
  add_subdirectory(tests/fuzz)
  return()
endif()

add_subdirectory(src)
add_subdirectory(src/python)
add_subdirectory(src/octave)
add_subdirectory(plugins)
add_subdirectory(tests)
