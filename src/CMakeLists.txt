# One library per module; each depends only on those to its left:
# sdk (C header) <- core (Eigen) <- scene (YAML) <- model (Simbody) <- host (dlopen) <- flight <- sweep
# <- app.

# The plugin SDK: the C ABI header and the C++ helper for writing plugins.
add_library(hb_sdk INTERFACE)
add_library(hummingbird::sdk ALIAS hb_sdk)
target_include_directories(hb_sdk INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/sdk/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hb_sdk INTERFACE nlohmann_json::nlohmann_json)
set_target_properties(hb_sdk PROPERTIES EXPORT_NAME sdk)

# Core maths, no Simbody: mixer, hand-derived ODE, linearization, dlqr, the references (trajectory/).
# Also part of the SDK so a user's controller can derive gains the same way lqr_hover does.
add_library(hb_core STATIC
  core/mixer.cc
  core/linearize.cc
  core/dlqr.cc
  core/lqr_design.cc
  core/wind.cc
  core/flatness.cc
  trajectory/reference.cc
  trajectory/septic_spline.cc
  trajectory/tangent_yaw.cc)
add_library(hummingbird::core ALIAS hb_core)
target_include_directories(hb_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/hummingbird>)
target_link_libraries(hb_core PUBLIC hb_sdk Eigen3::Eigen
  PRIVATE ${HB_SLICOT_STATIC} ${HB_LAPACK_STATIC} ${HB_BLAS_STATIC} gfortran)
# A controller plugin (a MODULE, ours or a user's built with find_package(Hummingbird)) keeps its
# copies to itself: --exclude-libs binds its SLICOT, LAPACK and BLAS calls inside the module, so a
# libblas.so.3 already in the process (Simbody's SimTKmath loads the system one) cannot replace them.
target_link_options(hb_core INTERFACE
  "$<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,MODULE_LIBRARY>:LINKER:--exclude-libs,libslicot.a:liblapack.a:libblas.a>")
target_compile_options(hb_core PRIVATE ${HB_WARNINGS})
set_target_properties(hb_core PROPERTIES EXPORT_NAME core OUTPUT_NAME hummingbird_core)

# Simbody, for every module that links it. Simbody calls LAPACK inside every flight (dgetrf_/dgetri_
# invert the free body's 6x6 articulated inertia, 14 times a sample with Merson). The static
# reference LAPACK and BLAS follow Simbody's libraries on the link line, so the linker takes from them
# every routine SimTKmath needs and exports it from the executable, where the dynamic loader finds it
# before the system libblas.so.3 / liblapack.so.3: a flight is the same bits whichever of those
# Debian selects (tests/blas_test.sh), in every program that links Simbody through this target.
add_library(hb_simbody INTERFACE)
target_link_libraries(hb_simbody INTERFACE ${Simbody_LIBRARIES} ${HB_LAPACK_STATIC} ${HB_BLAS_STATIC} gfortran)

# Against the cache's Release Simbody, an installed program or library must not need the cache: it
# may be cleared, and an install made by root would point every user at root's ~/.cache, which they
# cannot read. Simbody's three libraries are installed beside the rendering module (once), and
# hb_install_beside_simbody(FILE) gives the installed FILE (relative to the prefix) a RUNPATH that
# names them ($ORIGIN-relative, so any prefix works) and Open MPI's folders, in place of the build's.
# The build tree keeps its own (the cache): an $ORIGIN entry there would name a folder beside the
# build folder, which may be anyone's (a build in /tmp/build), and it would be searched for every
# library. The new RUNPATH is shorter than the build's, so it is written in place (file(RPATH_SET)):
# CMake's own install-time rewrite pads the build's RUNPATH with an empty entry, the working folder.
# tests/elf_test.sh checks the installed files load the prefix's copies, and the RUNPATHs.
if(HB_SIMBODY_IS_RELEASE)
  foreach(lib SimTKcommon SimTKmath SimTKsimbody)
    install(FILES $<TARGET_FILE:${lib}> DESTINATION ${CMAKE_INSTALL_LIBDIR}/hummingbird)
  endforeach()
endif()
function(hb_install_beside_simbody file)
  if(NOT HB_SIMBODY_IS_RELEASE)
    return()
  endif()
  get_filename_component(dir "/${file}" DIRECTORY)
  file(RELATIVE_PATH rel "${dir}" "/${CMAKE_INSTALL_LIBDIR}/hummingbird")
  set(dirs "$ORIGIN/${rel}")
  foreach(l ${MPI_C_LIBRARIES})
    get_filename_component(d "${l}" DIRECTORY)
    if(d AND NOT d MATCHES "^/(usr/)?lib(64)?(/${CMAKE_LIBRARY_ARCHITECTURE})?$")  # Not the system's.
      list(APPEND dirs "${d}")
    endif()
  endforeach()
  list(REMOVE_DUPLICATES dirs)
  list(JOIN dirs ":" rpath)
  string(REPLACE "$" "\\$" escaped "${rpath}")
  install(CODE "file(RPATH_SET FILE \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${file}\" NEW_RPATH \"${escaped}\")")
endfunction()

# Provenance: the program's version, the BLAS, LAPACK and Simbody this process loaded, and the sha256
# of input and plugin files, as every result file records it. Beside model (it asks the loaded Simbody
# for its version); no other module of ours. HB_DESIGNS_LINKAGE says whether hb_core's dlqr carries
# SLICOT, LAPACK and BLAS statically (then the shipped designs do not depend on the system BLAS).
get_target_property(HB_CORE_LINKS hb_core LINK_LIBRARIES)
if(HB_CORE_LINKS MATCHES "slicot[^;]*\\.a(;|$)")
  set(HB_DESIGNS_LINKAGE "linked statically")
else()
  set(HB_DESIGNS_LINKAGE "system LAPACK")
endif()
# GNU Nettle hashes the files (SHA-256 with the CPU's SHA instructions where it has them).
pkg_check_modules(NETTLE REQUIRED IMPORTED_TARGET GLOBAL nettle)
add_library(hb_provenance STATIC provenance/provenance.cc provenance/sha256.cc)
add_library(hummingbird::provenance ALIAS hb_provenance)
target_include_directories(hb_provenance PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(hb_provenance PUBLIC nlohmann_json::nlohmann_json
  PRIVATE hb_simbody hb_blas_threads PkgConfig::NETTLE ${CMAKE_DL_LIBS})
target_compile_options(hb_provenance PRIVATE ${HB_WARNINGS})
target_compile_definitions(hb_provenance PRIVATE HB_VERSION="${HB_VERSION_STRING}"
  HB_DESIGNS_LINKAGE="${HB_DESIGNS_LINKAGE}")

# Scene files: YAML -> validated Scene, with file/key/line in every error.
add_library(hb_scene STATIC scene/scene.cc scene/scene_sections.cc scene/vehicle_reader.cc
  scene/scene_reader.cc scene/scene_error.cc scene/yaml_reader.cc scene/yaml_document.cc
  scene/reference_reader.cc scene/reference_csv.cc scene/scene_keys.cc scene/scene_overrides.cc
  scene/scene_schema.cc scene/scene_quantities.cc)
add_library(hummingbird::scene ALIAS hb_scene)
target_link_libraries(hb_scene PUBLIC hb_core PRIVATE yaml-cpp nlohmann_json::nlohmann_json)
target_compile_options(hb_scene PRIVATE ${HB_WARNINGS})

# The Simbody model: free body, one Force::Custom per rotor, held input.
add_library(hb_model STATIC model/simbody_model.cc model/decorations.cc)
add_library(hummingbird::model ALIAS hb_model)
target_link_libraries(hb_model PUBLIC hb_core PRIVATE hb_simbody)
target_include_directories(hb_model SYSTEM PRIVATE ${Simbody_INCLUDE_DIR})
target_compile_options(hb_model PRIVATE ${HB_WARNINGS})

# Controller host: finds, loads and checks plugins; drives them.
# libelf (elfutils) reads a candidate's dynamic symbol table without loading it.
pkg_check_modules(LIBELF REQUIRED IMPORTED_TARGET GLOBAL libelf)
add_library(hb_host STATIC host/plugin_host.cc host/plugin_file.cc host/plugin_fault.cc host/home.cc)
add_library(hummingbird::host ALIAS hb_host)
target_link_libraries(hb_host PUBLIC hb_core PRIVATE ${CMAKE_DL_LIBS} PkgConfig::LIBELF)
target_compile_options(hb_host PRIVATE ${HB_WARNINGS})
target_compile_definitions(hb_host PRIVATE
  HB_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_FULL_LIBDIR}/hummingbird/plugins"
  HB_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/hummingbird"
  HB_INSTALL_LIBDIR="${CMAKE_INSTALL_LIBDIR}" HB_INSTALL_DATADIR="${CMAKE_INSTALL_DATADIR}"
  HB_BUILD_DIR="${PROJECT_BINARY_DIR}")

# The hand-derived reference simulation (Boost.Odeint), independent of Simbody.
add_library(hb_reference STATIC reference/reference_sim.cc)
add_library(hummingbird::reference ALIAS hb_reference)
target_link_libraries(hb_reference PUBLIC hb_core Boost::boost)
target_compile_options(hb_reference PRIVATE ${HB_WARNINGS})

# Offscreen rendering, no Simbody, in two parts. hb_render: the camera maths and the loader, free of
# GL. hummingbird_render.so: the OSMesa drawing and the software overlay composited onto its frames,
# a module dlopen()ed only by a process that draws, so
# run --no-frames --no-movie, compare, analyze and sweep never load OSMesa and the LLVM under it.
add_library(hb_render STATIC render/camera.cc)
add_library(hummingbird::render ALIAS hb_render)
target_link_libraries(hb_render PUBLIC hb_core)
target_compile_options(hb_render PRIVATE ${HB_WARNINGS})
# The module's loader, apart so that the module itself does not link the ELF reader.
add_library(hb_render_loader STATIC render/module_loader.cc)
target_link_libraries(hb_render_loader PUBLIC hb_render PRIVATE hb_host ${CMAKE_DL_LIBS})
target_compile_options(hb_render_loader PRIVATE ${HB_WARNINGS})
target_compile_definitions(hb_render_loader PRIVATE HB_VERSION="${HB_VERSION_STRING}"
  HB_BUILD_RENDER_DIR="${PROJECT_BINARY_DIR}" HB_INSTALL_LIBDIR="${CMAKE_INSTALL_LIBDIR}"
  HB_INSTALL_RENDER_DIR="${CMAKE_INSTALL_FULL_LIBDIR}/hummingbird")
add_library(hb_render_module MODULE render/renderer.cc render/unit_meshes.cc render/overlay.cc)
target_link_libraries(hb_render_module PRIVATE hb_render PkgConfig::OSMESA)
target_include_directories(hb_render_module SYSTEM PRIVATE ${STB_INCLUDE_DIR})
target_compile_options(hb_render_module PRIVATE ${HB_WARNINGS})
target_compile_definitions(hb_render_module PRIVATE HB_VERSION="${HB_VERSION_STRING}")
set_target_properties(hb_render_module PROPERTIES OUTPUT_NAME hummingbird_render PREFIX ""
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS hb_render_module LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/hummingbird)

# One flight: the sample-and-hold loop, its outcomes, the controller watchdog and stop requests.
# Writes no files; `run`, `compare` and sweeps all stand on it.
add_library(hb_flight STATIC flight/flight.cc flight/sensors.cc flight/stop.cc flight/target.cc
  flight/stepper.cc flight/watchdog.cc)
add_library(hummingbird::flight ALIAS hb_flight)
target_link_libraries(hb_flight PUBLIC hb_scene hb_model hb_host PRIVATE Threads::Threads nlohmann_json::nlohmann_json)
target_compile_options(hb_flight PRIVATE ${HB_WARNINGS})

# Sweeps: the sweep file, each flight's scenes (a pure function of the sweep and the flight index),
# the metrics of a flight and the thread pool. Writes no files; hb_sweep_job does.
add_library(hb_sweep STATIC sweep/sweep.cc sweep/sweep_file.cc sweep/flight_scenes.cc
  sweep/flight_metrics.cc sweep/runner.cc)
add_library(hummingbird::sweep ALIAS hb_sweep)
target_link_libraries(hb_sweep PUBLIC hb_flight hb_scene hb_host yaml-cpp PRIVATE nlohmann_json::nlohmann_json
  Threads::Threads)
target_compile_options(hb_sweep PRIVATE ${HB_WARNINGS})

# The processes of a sweep: one, or the ranks of an MPI launch. No MPI type in its header.
add_library(hb_cluster STATIC cluster/cluster.cc)
target_include_directories(hb_cluster PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_compile_options(hb_cluster PRIVATE ${HB_WARNINGS})
if(MPI_C_FOUND)
  target_link_libraries(hb_cluster PRIVATE MPI::MPI_C)
  # The C API only: OMPI_SKIP_MPICXX keeps the deprecated C++ bindings out of mpi.h.
  target_compile_definitions(hb_cluster PRIVATE HB_WITH_MPI OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
endif()

# BLAS on one thread (platform/blas_threads.h): the executable's pre-init environment, and a guard a
# sweep holds in processes whose main() is not ours (Python, Octave).
add_library(hb_blas_threads STATIC platform/blas_threads.cc)
target_include_directories(hb_blas_threads PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(hb_blas_threads PRIVATE ${CMAKE_DL_LIBS})
target_compile_options(hb_blas_threads PRIVATE ${HB_WARNINGS})

# Processes and descriptors: child processes without a shell (ffmpeg, gnuplot), a fork-watched child
# for a run or a sweep flight, descriptors 0-2. Used by the CLI, and by figures and media for their
# child programs; never by a room that flies.
add_library(hb_platform STATIC platform/child_process.cc platform/cores.cc platform/progress_bar.cc
  platform/signals.cc platform/std_streams.cc platform/supervise.cc)
target_link_libraries(hb_platform PUBLIC hb_flight hb_blas_threads)
target_compile_options(hb_platform PRIVATE ${HB_WARNINGS})

# The output folder (transaction, lock, manifest) and the files written into it: state.csv,
# measured.csv, summary.json, pictures checked whole, PNG frames.
add_library(hb_output STATIC output/output_folder.cc output/folder_entries.cc output/process_identity.cc
  output/writers.cc output/picture_files.cc)
target_link_libraries(hb_output PUBLIC hb_flight nlohmann_json::nlohmann_json PRIVATE PNG::PNG)
target_compile_options(hb_output PRIVATE ${HB_WARNINGS})
target_compile_definitions(hb_output PRIVATE HB_VERSION="${HB_VERSION_STRING}")

# Every figure: the gnuplot runner, a run's six plots, the comparator's error plot, a sweep's maps.
add_library(hb_figures STATIC figures/gnuplot.cc figures/plots.cc figures/sweep_plots.cc figures/sweep_axes.cc
  figures/sweep_sets.cc figures/sweep_maps.cc figures/sweep_curves.cc figures/sweep_overlay.cc
  figures/overlay_plots.cc)
target_link_libraries(hb_figures PUBLIC hb_sweep hb_output PRIVATE hb_platform Threads::Threads)
target_compile_options(hb_figures PRIVATE ${HB_WARNINGS})

# Frames and movie: the recorded frame states drawn by the render module, PNG-encoded on a worker
# thread and streamed to ffmpeg.
add_library(hb_media STATIC render/media.cc render/movie_view.cc)
target_link_libraries(hb_media PUBLIC hb_flight hb_render_loader PRIVATE hb_output hb_platform Threads::Threads)
target_compile_options(hb_media PRIVATE ${HB_WARNINGS})

# Homework problems 1, 3 and 4 for a scene, as numbers (W, bounding, hover, Ac, Bc, Ad, Bd, Kd).
add_library(hb_analysis STATIC analysis/analysis.cc)
target_link_libraries(hb_analysis PUBLIC hb_scene hb_output)
target_compile_options(hb_analysis PRIVATE ${HB_WARNINGS})

# The comparator: Simbody's flight against the hand-derived reference, sample by sample.
add_library(hb_comparator STATIC reference/comparator.cc reference/compare_files.cc)
target_link_libraries(hb_comparator PUBLIC hb_flight hb_reference PRIVATE hb_output)
target_compile_options(hb_comparator PRIVATE ${HB_WARNINGS})

# A whole sweep as one call (sweep/sweep_job.h): the input checked on every rank, rank 0's output
# folder, journal and --resume, the local pool, rank 0's dispatcher, a worker rank's outbox, the
# flights in a watched child. Prints nothing, never exits: the CLI and the bindings stand on it.
add_library(hb_sweep_job STATIC
  sweep/sweep_job.cc
  sweep/job_input.cc
  sweep/job_output.cc
  sweep/results.cc
  sweep/flight_tape.cc
  sweep/pool.cc
  sweep/dispatcher.cc
  sweep/outbox.cc
  sweep/supervisor.cc)
add_library(hummingbird::sweep_job ALIAS hb_sweep_job)
target_link_libraries(hb_sweep_job PUBLIC hb_sweep hb_output hb_cluster hb_provenance
  PRIVATE hb_figures hb_platform nlohmann_json::nlohmann_json Threads::Threads)
target_compile_options(hb_sweep_job PRIVATE ${HB_WARNINGS})

# libhummingbird's C++ API (api/hummingbird/api.h): what the command line, Python and Octave share.
add_library(hb_api STATIC api/scene_file.cc api/fly.cc api/write.cc api/analyze_compare.cc api/sweep.cc
  api/read_flight.cc api/plot.cc)
add_library(hummingbird::api ALIAS hb_api)
target_include_directories(hb_api PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/api>)
target_link_libraries(hb_api PUBLIC hb_flight hb_sweep hb_analysis hb_comparator hb_media hb_figures hb_output
  hb_provenance hb_sweep_job yaml-cpp)
target_compile_options(hb_api PRIVATE ${HB_WARNINGS})
target_compile_definitions(hb_api PRIVATE HB_BUILD_DIR="${PROJECT_BINARY_DIR}" HB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The application: run / analyze / compare / plugins / sweep / plot.
add_library(hb_app STATIC
  app/analyze.cc
  app/compare.cc
  app/plugins.cc
  app/prepare.cc
  app/plot.cc
  app/run.cc
  app/sweep.cc)
add_library(hummingbird::app ALIAS hb_app)
target_link_libraries(hb_app PUBLIC hb_api hb_flight hb_sweep hb_sweep_job hb_cluster hb_provenance hb_comparator hb_media
  hb_figures hb_output hb_platform nlohmann_json::nlohmann_json
  PRIVATE Threads::Threads)
target_compile_definitions(hb_app PRIVATE HB_VERSION="${HB_VERSION_STRING}")
target_compile_options(hb_app PRIVATE ${HB_WARNINGS})

add_executable(hummingbird app/main.cc)
add_dependencies(hummingbird hb_render_module)
target_link_libraries(hummingbird PRIVATE hb_app CLI11::CLI11)
target_compile_options(hummingbird PRIVATE ${HB_WARNINGS})
# Plugins are found from the folder of the file holding the library (host/home.h: build/plugins for
# this executable) or in the install prefix.
set_target_properties(hummingbird PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

install(TARGETS hummingbird RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
hb_install_beside_simbody(${CMAKE_INSTALL_BINDIR}/hummingbird)
# The man page and the bash completion, made from the program's own help text and scene schema
# (`hummingbird --help`, each subcommand's --help, `hummingbird completion-keys`) by cmake/cli_docs.py.
add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/hummingbird.1 ${PROJECT_BINARY_DIR}/hummingbird.bash
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/cmake/cli_docs.py $<TARGET_FILE:hummingbird> ${PROJECT_BINARY_DIR}
  DEPENDS hummingbird ${PROJECT_SOURCE_DIR}/cmake/cli_docs.py
  COMMENT "Generating hummingbird.1 and the bash completion from the help text" VERBATIM)
add_custom_target(hummingbird_cli_docs ALL DEPENDS ${PROJECT_BINARY_DIR}/hummingbird.1 ${PROJECT_BINARY_DIR}/hummingbird.bash)
install(FILES ${PROJECT_BINARY_DIR}/hummingbird.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES ${PROJECT_BINARY_DIR}/hummingbird.bash DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions
  RENAME hummingbird)
# The shipped scenes: `hummingbird run scenes/hover.yaml` finds them from any folder (see find_scene).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenes DESTINATION ${CMAKE_INSTALL_DATADIR}/hummingbird)
# The shipped sweeps: their scene: ../scenes/... finds the installed scenes beside them.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/sweeps DESTINATION ${CMAKE_INSTALL_DATADIR}/hummingbird)
install(TARGETS hb_sdk hb_core EXPORT HummingbirdTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY sdk/include/hummingbird DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES core/vehicle.h core/mixer.h core/euler_ode.h core/linearize.h core/dlqr.h core/lqr_design.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hummingbird/core)
install(FILES trajectory/reference.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hummingbird/trajectory)
install(EXPORT HummingbirdTargets NAMESPACE Hummingbird::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Hummingbird)
include(CMakePackageConfigHelpers)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/HummingbirdConfig.cmake.in
  ${PROJECT_BINARY_DIR}/HummingbirdConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Hummingbird)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/HummingbirdConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/HummingbirdConfig.cmake
  ${PROJECT_BINARY_DIR}/HummingbirdConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Hummingbird)
