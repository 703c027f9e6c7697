# Tests: GoogleTest units per module, the CLI end to end, the SDK out of tree, Simbody under valgrind.
find_package(GTest REQUIRED)
include(GoogleTest)
add_subdirectory(faulty_plugins)

function(hb_test name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${HB_WARNINGS})
  target_compile_definitions(${name} PRIVATE HB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    HB_BUILD_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

hb_test(mixer_test hb_core)
hb_test(analysis_test hb_core)
hb_test(trajectory_test hb_core)
hb_test(scene_test hb_scene)
hb_test(scene_reference_test hb_scene)
hb_test(scene_overrides_test hb_scene)
hb_test(scene_quantities_test hb_scene)
hb_test(model_test hb_app)
hb_test(compare_test hb_app)
hb_test(tracking_test hb_app)
hb_test(lqr_test hb_app)
hb_test(effects_test hb_app)
add_dependencies(effects_test hover_feedforward lqr_hover pd_hover)
hb_test(render_test hb_app)
target_include_directories(render_test SYSTEM PRIVATE ${STB_INCLUDE_DIR})
add_dependencies(render_test lqr_hover)
hb_test(frames_test hb_app)
add_dependencies(frames_test lqr_hover hover_feedforward se3_tracking)
hb_test(plots_test hb_app)
target_include_directories(plots_test SYSTEM PRIVATE ${STB_INCLUDE_DIR})
add_dependencies(plots_test lqr_hover se3_tracking)
hb_test(sweep_plots_test hb_figures)
target_include_directories(sweep_plots_test SYSTEM PRIVATE ${STB_INCLUDE_DIR})
add_dependencies(lqr_test lqr_hover)
add_dependencies(compare_test hover_feedforward lqr_hover)
add_dependencies(tracking_test lqr_hover se3_tracking update_error)
add_dependencies(model_test hover_feedforward abi_mismatch wrong_size no_entry create_fails
  update_error nan_output throws)
hb_test(sweep_test hb_sweep)
hb_test(api_test hb_api)
add_dependencies(api_test lqr_hover se3_tracking)
hb_test(streaming_test hb_api)
add_dependencies(streaming_test lqr_hover se3_tracking)
add_dependencies(sweep_test lqr_hover pd_hover hover_feedforward slow)
hb_test(sweep_api_test hb_sweep_job)
add_dependencies(sweep_api_test lqr_hover)
hb_test(provenance_test hb_provenance)
add_dependencies(provenance_test lqr_hover)
hb_test(host_test hb_host)
hb_test(watchdog_test hb_flight)
add_dependencies(host_test lqr_hover pd_hover hover_feedforward abi_mismatch wrong_size no_entry
  create_fails update_error)
add_dependencies(host_test wrong_render_version hb_render_module)

add_test(NAME cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
add_test(NAME tracking_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tracking_cli_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
add_test(NAME plot_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/plot_cli_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(plot_cli PROPERTIES SKIP_RETURN_CODE 77)
add_test(NAME set_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/set_cli_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
add_test(NAME effects_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/effects_cli_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
add_test(NAME sweep_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep_cli_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
add_test(NAME blas COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/blas_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
# Nothing spins: --jobs 1 is one core under either BLAS. Alone on the machine, so its control (a
# spinning OpenBLAS worker, asked for) has a second core to show itself on.
add_test(NAME cores COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cores_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(cores PROPERTIES RUN_SERIAL ON)
# An idle MPI rank sleeps (cluster/cluster.cc): under 1 % of a core.
add_test(NAME mpi_idle COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi_idle_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
add_test(NAME provenance_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/provenance_cli_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
add_test(NAME sizes COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/sizes.py 80 500 ${PROJECT_SOURCE_DIR}/src)
add_test(NAME crash_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/crash_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
add_test(NAME shipped_sweeps COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/shipped_sweeps_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
# The longest test (4600 flights): started first so that it overlaps the others.
set_tests_properties(shipped_sweeps PROPERTIES COST 10000)
add_test(NAME trust COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/trust_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
add_test(NAME signals COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/signals_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
if(HB_SANITIZE)
  set(HB_HARDENED 0)
else()
  set(HB_HARDENED 1)
endif()
add_test(NAME elf COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/elf_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${HB_HARDENED})
add_test(NAME sdk_out_of_tree COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sdk_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
# Debian's Simbody 3.7 corrupts the heap when its headers see NDEBUG: run a real flight under
# valgrind so any regression of the build flags shows as an invalid write. Under valgrind a create()
# (the dlqr design) runs about 50 times slower, and beside the other tests it once took longer than
# the default controller.time_limit of 1 s: the limit is raised, the memory checks are not.
find_program(VALGRIND valgrind)
if(VALGRIND)
  add_test(NAME simbody_valgrind COMMAND ${VALGRIND} --error-exitcode=99 --quiet
    $<TARGET_FILE:hummingbird> run ${PROJECT_SOURCE_DIR}/scenes/hover.yaml --duration 0.3
    --out ${PROJECT_BINARY_DIR}/valgrind_run --no-frames --no-movie --no-plots --quiet --set controller.time_limit=120)
  # The same with every realism effect on (rotor speeds as Measure::Integrate states, two more force
  # kinds).
  add_test(NAME simbody_valgrind_effects COMMAND ${VALGRIND} --error-exitcode=99 --quiet
    $<TARGET_FILE:hummingbird> run ${PROJECT_SOURCE_DIR}/scenes/windy.yaml --duration 0.05
    --out ${PROJECT_BINARY_DIR}/valgrind_run_effects --no-frames --no-movie --no-plots --quiet
    --set controller.time_limit=120)
endif()
add_subdirectory(bench)
# The Python module's pytest suite (tests/python), from a folder of its own so that the module's
# shipped scenes and plugins are found from its own file; skipped, saying why, without the module.
if(HB_PYTHON_MODULE)
  add_test(NAME python_api COMMAND ${Python3_EXECUTABLE} -m pytest ${CMAKE_CURRENT_SOURCE_DIR}/python -q
    -p no:cacheprovider -rs WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python_api PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;HB_BUILD=${PROJECT_BINARY_DIR};HUMMINGBIRD_PLUGIN_PATH=")
  foreach(example homework4 my_controller)
    add_test(NAME python_example_${example} COMMAND ${Python3_EXECUTABLE}
      ${PROJECT_SOURCE_DIR}/examples/python/${example}.py --out ${CMAKE_CURRENT_BINARY_DIR}/python_${example}
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(python_example_${example} PROPERTIES ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python")
  endforeach()
else()
  add_test(NAME python_api COMMAND sh -c "echo 'python_api: SKIPPED: ${HB_PYTHON_WHY}'; exit 77")
  set_tests_properties(python_api PROPERTIES SKIP_RETURN_CODE 77)
endif()
# The Octave functions' tests (tests/octave) and example, run in octave-cli from a folder of their
# own; skipped, saying why, without mkoctfile (then nothing was built) or octave-cli.
find_program(HB_OCTAVE_CLI octave-cli)
if(HB_OCTAVE_MEX AND HB_OCTAVE_CLI)
  set(hb_octave_scratch ${CMAKE_CURRENT_BINARY_DIR}/octave_api)
  file(MAKE_DIRECTORY ${hb_octave_scratch})
  add_test(NAME octave_api COMMAND ${HB_OCTAVE_CLI} --no-gui -q --eval
    "addpath('${HB_OCTAVE_DIR}'); source('${CMAKE_CURRENT_SOURCE_DIR}/octave/test_hummingbird.m')"
    WORKING_DIRECTORY ${hb_octave_scratch})
  set_tests_properties(octave_api PROPERTIES
    ENVIRONMENT "HB_BUILD=${PROJECT_BINARY_DIR};HB_SOURCE=${PROJECT_SOURCE_DIR};HUMMINGBIRD_PLUGIN_PATH=")
  add_test(NAME octave_sigint COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/octave/sigint_test.sh
    ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(octave_sigint PROPERTIES ENVIRONMENT "HUMMINGBIRD_PLUGIN_PATH=")
  add_test(NAME octave_example_homework4 COMMAND ${HB_OCTAVE_CLI} --no-gui -q --eval
    "if isempty (pkg ('list', 'control')), disp ('octave_example_homework4: SKIPPED: octave-control is not installed'), exit (77), end, addpath ('${HB_OCTAVE_DIR}'); source ('${PROJECT_SOURCE_DIR}/examples/octave/homework4.m')"
    WORKING_DIRECTORY ${hb_octave_scratch})
  set_tests_properties(octave_example_homework4 PROPERTIES SKIP_RETURN_CODE 77 ENVIRONMENT "HUMMINGBIRD_PLUGIN_PATH=")
else()
  foreach(t octave_api octave_sigint octave_example_homework4)
    add_test(NAME ${t} COMMAND sh -c "echo '${t}: SKIPPED: no Octave functions (mkoctfile from liboctave-dev) or no octave-cli'; exit 77")
    set_tests_properties(${t} PROPERTIES SKIP_RETURN_CODE 77)
  endforeach()
endif()
