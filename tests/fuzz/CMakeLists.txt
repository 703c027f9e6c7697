# Built only with clang (-DHB_FUZZ=ON, see scripts/fuzz.sh): libFuzzer with ASan and UBSan.
add_executable(scene_fuzzer scene_fuzzer.cc)
target_link_libraries(scene_fuzzer PRIVATE hb_scene)
target_compile_options(scene_fuzzer PRIVATE -fsanitize=fuzzer)
target_link_options(scene_fuzzer PRIVATE -fsanitize=fuzzer)
