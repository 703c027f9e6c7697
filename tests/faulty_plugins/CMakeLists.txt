# Plugins that misbehave on purpose, one fault each, for the host's tests.
foreach(name abi_mismatch wrong_size no_entry create_fails update_error nan_output slow slow_create)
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
