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
# A full disk on demand (LD_PRELOAD), for the sweep's end-of-run failure tests.
add_library(enospc_shim MODULE enospc_shim.c)
target_link_libraries(enospc_shim PRIVATE ${CMAKE_DL_LIBS})
target_compile_options(enospc_shim PRIVATE -w)
set_target_properties(enospc_shim PROPERTIES PREFIX ""
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests/faulty_plugins)
