# Google Benchmark target for the performance figures of docs/performance.md. Not a test: run it by hand.
find_package(benchmark REQUIRED)
add_executable(hummingbird_bench hummingbird_bench.cc overhead_bench.cc)
target_link_libraries(hummingbird_bench PRIVATE hb_app benchmark::benchmark)
# overhead_bench.cc steps the flight's own Simbody system (model/simbody_parts.h).
target_include_directories(hummingbird_bench SYSTEM PRIVATE ${Simbody_INCLUDE_DIR})
target_compile_definitions(hummingbird_bench PRIVATE HB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HB_BUILD_DIR="${PROJECT_BINARY_DIR}")
add_dependencies(hummingbird_bench lqr_hover hb_render_module)
