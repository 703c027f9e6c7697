# Built only with clang (-DHB_FUZZ=ON, see run_fuzzer.sh): libFuzzer with ASan and UBSan, one target
# per reader of user files.
foreach(name scene_fuzzer sweep_fuzzer)
  add_executable(${name} ${name}.cc)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE HB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
target_link_libraries(scene_fuzzer PRIVATE hb_scene)
target_link_libraries(sweep_fuzzer PRIVATE hb_sweep)
