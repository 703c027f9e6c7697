# Plugins that misbehave on purpose, one fault each, for the host's tests.
foreach(name abi_mismatch wrong_size no_entry create_fails update_error nan_output slow slow_create
    crash)
  add_library(${name} MODULE ${name}.c)
  target_link_libraries(${name} PRIVATE hummingbird::sdk)
  target_compile_options(${name} PRIVATE -w)
  set_target_properties(${name} PROPERTIES PREFIX "" C_VISIBILITY_PRESET hidden
    LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests/faulty_plugins)
endforeach()
add_library(throws MODULE throws.cc)
target_link_libraries(throws PRIVATE hummingbird::sdk)
set_target_properties(throws PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests/faulty_plugins)
# Working plugins whose reported name is not their file name.
foreach(name renamed odd_name)
  add_library(${name} MODULE named.c)
  target_link_libraries(${name} PRIVATE hummingbird::sdk)
  target_compile_options(${name} PRIVATE -w)
  set_target_properties(${name} PROPERTIES PREFIX "" C_VISIBILITY_PRESET hidden
    LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests/faulty_plugins)
endforeach()
target_compile_definitions(odd_name PRIVATE HB_ODD_NAME)
# Would-be rendering modules that the loader must refuse: one of another version, one of this version
# without the create function. Each has a constructor that writes the file $HB_TEST_MARKER, so a test
# can tell whether any of its code ran.
foreach(name wrong_render_version no_render_create)
  add_library(${name} MODULE render_impostor.c)
  target_compile_options(${name} PRIVATE -w)
  set_target_properties(${name} PROPERTIES PREFIX "" C_VISIBILITY_PRESET hidden
    LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests/faulty_plugins)
endforeach()
target_compile_definitions(wrong_render_version PRIVATE IMPOSTOR_VERSION="hummingbird 0.0.1-other")
target_compile_definitions(no_render_create PRIVATE IMPOSTOR_VERSION="hummingbird ${HB_VERSION_STRING}")
# A full disk on demand (LD_PRELOAD), for the sweep's end-of-run failure tests.
add_library(enospc_shim MODULE enospc_shim.c)
target_link_libraries(enospc_shim PRIVATE ${CMAKE_DL_LIBS})
target_compile_options(enospc_shim PRIVATE -w)
set_target_properties(enospc_shim PROPERTIES PREFIX ""
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests/faulty_plugins)
