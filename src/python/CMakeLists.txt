# The Python module `hummingbird` (pybind11 over the library API): built into
# ${CMAKE_BINARY_DIR}/python/hummingbird/ (__init__.py, the compiled _hummingbird, the type stubs and
# py.typed), so PYTHONPATH=build/python imports it from anywhere; installed where Debian's python3
# finds it. Debian's pybind11-dev, python3-dev and python3-numpy; without pybind11 the build goes on.
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH
  "The python3 the module is built for (Debian's, which has numpy; a pyenv one first on PATH has not)")
if(HB_SANITIZE)
  # python3 itself is not built with ASan: the module could only be loaded with libasan preloaded.
  # The Release build tests the module; the sanitizer build tests the library under it.
  message(STATUS "Hummingbird: no Python module in the sanitizer build")
  set(HB_PYTHON_MODULE OFF PARENT_SCOPE)
  set(HB_PYTHON_WHY "the sanitizer build has no Python module (python3 is not built with ASan)" PARENT_SCOPE)
  return()
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "Hummingbird: no Python module (needs pybind11-dev and python3-dev for ${Python3_EXECUTABLE})")
  set(HB_PYTHON_MODULE OFF PARENT_SCOPE)
  set(HB_PYTHON_WHY "the hummingbird module was not built (pybind11-dev, python3-dev missing)" PARENT_SCOPE)
  return()
endif()
set(HB_PYTHON_MODULE ON PARENT_SCOPE)
set(HB_PYTHON_DIR ${PROJECT_BINARY_DIR}/python/hummingbird)

# A SHARED library with pybind11's flags rather than pybind11_add_module's MODULE: hb_core hides its
# static SLICOT, LAPACK and BLAS inside a MODULE (a plugin's --exclude-libs), but here they must be
# exported, as the executable exports them. Python loads the module RTLD_LOCAL, so Simbody's dgetrf_
# then binds to the module's own reference copy (first in the module's scope), not to the
# liblapack.so.3 Debian selects (OpenBLAS once octave is installed), and a flight is the CLI's bits.
add_library(_hummingbird SHARED module.cc errors.cc scene.cc controller.cc fly.cc analyze.cc
  simulation.cc sweep.cc)
set_target_properties(_hummingbird PROPERTIES PREFIX "" SUFFIX ".${Python3_SOABI}${CMAKE_SHARED_MODULE_SUFFIX}"
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(_hummingbird PRIVATE pybind11::module hb_api)
target_compile_options(_hummingbird PRIVATE ${HB_WARNINGS})
target_compile_definitions(_hummingbird PRIVATE HB_VERSION="${HB_VERSION_STRING}")
# The module is one file holding the whole library: plugins and scenes are found from its folder
# (host/home.h), which is in the build tree, so from build/plugins and the source tree's scenes/.
set_target_properties(_hummingbird PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${HB_PYTHON_DIR})
add_dependencies(_hummingbird hb_render_module)
set(HB_PYTHON_FILES __init__.py __init__.pyi py.typed)
foreach(f ${HB_PYTHON_FILES})
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/hummingbird/${f} ${HB_PYTHON_DIR}/${f} COPYONLY)
endforeach()

# Debian's python3 looks in /usr/lib/python3/dist-packages for the /usr prefix and in
# lib/python3.X/dist-packages under /usr/local.
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(hb_python_default lib/python3/dist-packages)
else()
  set(hb_python_default lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages)
endif()
set(HB_PYTHON_INSTALL_DIR ${hb_python_default} CACHE STRING "Where `cmake --install` puts the Python package (under the prefix)")
install(TARGETS _hummingbird LIBRARY DESTINATION ${HB_PYTHON_INSTALL_DIR}/hummingbird)
hb_install_beside_simbody(${HB_PYTHON_INSTALL_DIR}/hummingbird/$<TARGET_FILE_NAME:_hummingbird>)
foreach(f ${HB_PYTHON_FILES})
  install(FILES ${HB_PYTHON_DIR}/${f} DESTINATION ${HB_PYTHON_INSTALL_DIR}/hummingbird)
endforeach()
install(CODE "message(STATUS \"Hummingbird: the Python module is in \${CMAKE_INSTALL_PREFIX}/${HB_PYTHON_INSTALL_DIR}/hummingbird (import hummingbird with ${Python3_EXECUTABLE})\")")
