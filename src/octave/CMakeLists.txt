# The Octave front end (hummingbird_fly, hummingbird_analyze, hummingbird_read): plain mex.h sources
# over the library API, built into ${CMAKE_BINARY_DIR}/octave/ so that addpath('build/octave') gives
# the three functions. Two files: libhummingbird_octave.so (the gateway and the whole library; itself a
# complete MEX file) and __hummingbird__.mex, a loader built with `mkoctfile --mex` that opens it with
# RTLD_DEEPBIND (see loader.c: the flight's bits inside Octave). Without mkoctfile the build goes on.
# Not with the sanitizers: a sanitized library cannot be loaded into an octave-cli that is not.
if(HB_SANITIZE)
  message(STATUS "Hummingbird: no Octave functions in a sanitizer build (octave-cli is not instrumented)")
  set(HB_OCTAVE_MEX OFF PARENT_SCOPE)
  return()
endif()
find_program(HB_MKOCTFILE mkoctfile)
if(NOT HB_MKOCTFILE)
  message(STATUS "Hummingbird: no Octave functions (needs mkoctfile from liboctave-dev)")
  set(HB_OCTAVE_MEX OFF PARENT_SCOPE)
  return()
endif()
execute_process(COMMAND ${HB_MKOCTFILE} -p OCTINCLUDEDIR OUTPUT_VARIABLE HB_OCTAVE_INCLUDE_DIR
  OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE hb_rc)
if(NOT hb_rc EQUAL 0 OR NOT EXISTS ${HB_OCTAVE_INCLUDE_DIR}/mex.h)
  message(STATUS "Hummingbird: no Octave functions (${HB_MKOCTFILE} -p OCTINCLUDEDIR gave no folder with mex.h)")
  set(HB_OCTAVE_MEX OFF PARENT_SCOPE)
  return()
endif()
set(HB_OCTAVE_MEX ON PARENT_SCOPE)
set(HB_OCTAVE_DIR ${PROJECT_BINARY_DIR}/octave)
set(HB_OCTAVE_DIR ${HB_OCTAVE_DIR} PARENT_SCOPE)
message(STATUS "Hummingbird: Octave functions in ${HB_OCTAVE_DIR} (${HB_MKOCTFILE})")

# The gateway and everything it flies, as one shared library with the reference LAPACK and BLAS
# exported (as the executable and the Python module export them): Simbody's dgetrf_ binds to them
# when the loader opens this file with RTLD_DEEPBIND. The mx and mex calls are Octave's own, found in
# the process at load time, as in any MEX file mkoctfile links.
add_library(hb_octave SHARED gateway.cc mx.cc fly.cc handle_controller.cc analyze.cc read.cc interrupt.cc)
set_target_properties(hb_octave PROPERTIES OUTPUT_NAME hummingbird_octave
  LIBRARY_OUTPUT_DIRECTORY ${HB_OCTAVE_DIR} CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(hb_octave SYSTEM PRIVATE ${HB_OCTAVE_INCLUDE_DIR} ${HB_OCTAVE_INCLUDE_DIR}/..)
target_compile_definitions(hb_octave PRIVATE HB_OCTAVE HB_VERSION="${HB_VERSION_STRING}")
target_link_libraries(hb_octave PRIVATE hb_api)
target_compile_options(hb_octave PRIVATE ${HB_WARNINGS})
add_dependencies(hb_octave hb_render_module)

# The MEX file Octave calls, by Octave's own MEX compiler, with full RELRO as everything built here.
set(HB_OCTAVE_LOADER ${HB_OCTAVE_DIR}/__hummingbird__.mex)
add_custom_command(OUTPUT ${HB_OCTAVE_LOADER}
  COMMAND ${HB_MKOCTFILE} --mex -o ${HB_OCTAVE_LOADER} ${CMAKE_CURRENT_SOURCE_DIR}/loader.c -ldl -Wl,-z,relro,-z,now
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/loader.c
  COMMENT "mkoctfile --mex: octave/__hummingbird__.mex" VERBATIM)
set(HB_OCTAVE_FILES hummingbird_fly.m hummingbird_analyze.m hummingbird_read.m __hummingbird_call__.m)
set(hb_octave_copies)
foreach(f ${HB_OCTAVE_FILES})
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/m/${f} ${HB_OCTAVE_DIR}/${f} COPYONLY)
endforeach()
add_custom_target(hb_octave_mex ALL DEPENDS ${HB_OCTAVE_LOADER} hb_octave)

# Installed into one folder to addpath (binaries and .m files together): <prefix>/lib/hummingbird/octave.
set(HB_OCTAVE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/hummingbird/octave CACHE STRING
  "Where `cmake --install` puts the Octave functions (under the prefix)")
install(TARGETS hb_octave LIBRARY DESTINATION ${HB_OCTAVE_INSTALL_DIR})
hb_install_beside_simbody(${HB_OCTAVE_INSTALL_DIR}/$<TARGET_FILE_NAME:hb_octave>)
install(PROGRAMS ${HB_OCTAVE_LOADER} DESTINATION ${HB_OCTAVE_INSTALL_DIR})
foreach(f ${HB_OCTAVE_FILES})
  install(FILES ${HB_OCTAVE_DIR}/${f} DESTINATION ${HB_OCTAVE_INSTALL_DIR})
endforeach()
install(CODE "message(STATUS \"Hummingbird: the Octave functions are in \${CMAKE_INSTALL_PREFIX}/${HB_OCTAVE_INSTALL_DIR} (addpath it in Octave)\")")
