# hb_choose_simbody(): sets HB_SIMBODY_CONFIG_DIR (the folder of the SimbodyConfig.cmake to use) and
# HB_SIMBODY_IS_RELEASE, from HB_SIMBODY (auto, release, debian).
#
# The Release build is the one scripts/setup.sh makes in
#   ${HB_CACHE_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/hummingbird}/simbody-<libsimbody-dev version>-<compiler>
# and is taken only when its hummingbird-build.txt, written last, is there (an interrupted build is
# not). The key is computed here the way setup.sh computes it, so a new compiler or a new Simbody
# package never picks up a build made for another.

function(hb_simbody_cache_prefix out)
  if(DEFINED ENV{HB_CACHE_DIR})
    set(cache "$ENV{HB_CACHE_DIR}")
  elseif(DEFINED ENV{XDG_CACHE_HOME} AND NOT "$ENV{XDG_CACHE_HOME}" STREQUAL "")
    set(cache "$ENV{XDG_CACHE_HOME}/hummingbird")
  else()
    set(cache "$ENV{HOME}/.cache/hummingbird")
  endif()
  execute_process(COMMAND dpkg-query -W -f=\${Version} libsimbody-dev
    OUTPUT_VARIABLE version OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0 OR version STREQUAL "")
    set(${out} "" PARENT_SCOPE)
    return()
  endif()
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    string(REGEX MATCH "^[0-9]+" major "${CMAKE_CXX_COMPILER_VERSION}")
    set(compiler "clang-${major}")
  else()
    set(compiler "gcc-${CMAKE_CXX_COMPILER_VERSION}")
  endif()
  set(${out} "${cache}/simbody-${version}-${compiler}" PARENT_SCOPE)
endfunction()

function(hb_choose_simbody)
  set(debian_dir "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/simbody")
  if(NOT HB_SIMBODY MATCHES "^(auto|release|debian)$")
    message(FATAL_ERROR "HB_SIMBODY is '${HB_SIMBODY}': expected auto, release or debian")
  endif()
  set(release_dir "")
  if(NOT HB_SIMBODY STREQUAL "debian")
    hb_simbody_cache_prefix(prefix)
    if(prefix AND EXISTS "${prefix}/hummingbird-build.txt")
      set(release_dir "${prefix}/lib/cmake/simbody")
    endif()
  endif()
  if(release_dir)
    message(STATUS "Hummingbird: Simbody 3.7 Release from ${prefix} (compiled with NDEBUG to match)")
    set(dir "${release_dir}")
    set(is_release ON)
  elseif(HB_SIMBODY STREQUAL "release")
    message(FATAL_ERROR "HB_SIMBODY=release, but no finished Release build of Simbody is at "
      "'${prefix}': run scripts/setup.sh (it builds one in about 4 minutes)")
  else()
    if(HB_SIMBODY STREQUAL "auto")
      message(NOTICE "Hummingbird: using Debian's Simbody (checks compiled in, flights about 2x slower); "
        "scripts/setup.sh builds the Release one once per machine (-DHB_SIMBODY=debian silences this)")
    endif()
    set(dir "${debian_dir}")
    set(is_release OFF)
  endif()
  # A change of choice must not keep the other Simbody that find_package cached.
  if(DEFINED CACHE{Simbody_DIR} AND NOT "$CACHE{Simbody_DIR}" STREQUAL "${dir}")
    unset(Simbody_DIR CACHE)
  endif()
  set(HB_SIMBODY_CONFIG_DIR "${dir}" PARENT_SCOPE)
  set(HB_SIMBODY_IS_RELEASE ${is_release} PARENT_SCOPE)
endfunction()
