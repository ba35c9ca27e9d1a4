# One <module>_test.cpp per module (GoogleTest), plus CLI tests that run the programs.
set(SDFDEM_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
add_executable(sdfdem_tests
  test_meshes.cpp
  atomic_file_test.cpp
  output_paths_test.cpp
  length_spec_test.cpp
  narrow_band_test.cpp
  mesh_import_test.cpp
  mesh_diagnosis_test.cpp
  winding_number_test.cpp
  mesh2sdf_cli_test.cpp
  sdfgrid_test.cpp
  sdfcheck_test.cpp
  geometries_test.cpp)
target_link_libraries(sdfdem_tests PRIVATE sdfdem_sdfcheck ${STB_LIBRARY} sdfdem_mesh2sdf GTest::gtest_main TBB::tbb assimp::assimp sdfdem_warnings)
target_compile_definitions(sdfdem_tests PRIVATE
  SDFDEM_TEST_DATA="${SDFDEM_TEST_DATA}"
  SDFDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SDFDEM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
include(GoogleTest)
set(_sdfdem_test_env "")
if(SDFDEM_SANITIZE MATCHES "address")
  # OpenVDB's own leak on truncated files (tests/lsan.supp); children inherit the setting.
  set(_sdfdem_test_env "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
endif()
gtest_discover_tests(sdfdem_tests DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "${_sdfdem_test_env}")
target_include_directories(sdfdem_tests SYSTEM PRIVATE ${STB_INCLUDE_DIR})
add_dependencies(sdfdem_tests mesh2sdf sdfcheck)

# The programs' shared front (cli/): exit codes of the error tiers, stop signals, --threads.
add_executable(cli_tests cli_test.cpp)
target_link_libraries(cli_tests PRIVATE sdfdem_cli GTest::gtest_main sdfdem_warnings)
gtest_discover_tests(cli_tests DISCOVERY_TIMEOUT 60)

# Solver tests, one executable per solver library so that each builds alone.
add_executable(scenario_tests scenario_test.cpp)
target_link_libraries(scenario_tests PRIVATE sdfdem_scenario GTest::gtest_main sdfdem_warnings)
target_compile_definitions(scenario_tests PRIVATE SDFDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(scenario_tests DISCOVERY_TIMEOUT 60)

add_executable(solver_io_tests solver_io_test.cpp)
target_link_libraries(solver_io_tests PRIVATE sdfdem_output sdfdem_sdfgrid OpenVDB::openvdb GTest::gtest_main sdfdem_warnings)
gtest_discover_tests(solver_io_tests DISCOVERY_TIMEOUT 60)

# The engine's pieces against analytic answers: insertion's diameter distributions, wall
# motion, the time-step check's thresholds.
add_executable(engine_tests insertion_test.cpp stream_insertion_test.cpp wall_motion_test.cpp time_step_check_test.cpp)
target_link_libraries(engine_tests PRIVATE sdfdem_engine GTest::gtest_main sdfdem_warnings)
gtest_discover_tests(engine_tests DISCOVERY_TIMEOUT 60)

# One fixed scenario's final state hash, the same from the engine at the build's SIMD level and
# from the engine at the x86-64 baseline (sdfdem_engine_sse2, solver/engine/CMakeLists.txt).
add_executable(determinism_tests determinism_test.cpp)
target_link_libraries(determinism_tests PRIVATE sdfdem_engine GTest::gtest_main sdfdem_warnings)
target_compile_definitions(determinism_tests PRIVATE SDFDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(determinism_tests DISCOVERY_TIMEOUT 60)
add_executable(determinism_sse2_tests determinism_test.cpp)
target_link_libraries(determinism_sse2_tests PRIVATE sdfdem_engine_sse2 GTest::gtest_main sdfdem_warnings)
target_compile_definitions(determinism_sse2_tests PRIVATE SDFDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(determinism_sse2_tests DISCOVERY_TIMEOUT 60 TEST_PREFIX "sse2.")

# The solver's physics against analytic answers; its SDF walls are made by mesh2sdf.
add_executable(solver_tests
  block_scheduler_test.cpp
  solver_test_support.cpp
  test_meshes.cpp
  simulation_test.cpp
  coarse_grain_test.cpp
  contact_models_test.cpp
  contact_record_test.cpp
  liggghts_comparison_test.cpp
  wall_shape_test.cpp
  crease_planes_test.cpp
  pair_force_batch_test.cpp
  neighbor_list_test.cpp
  spatial_order_test.cpp
  die_fill_test.cpp
  die_opening_test.cpp
  output_cadence_test.cpp
  run_memory_test.cpp
  checkpoint_test.cpp
  rank_group_test.cpp
  rank_balance_test.cpp
  halo_exchange_test.cpp
  mpi_ranks_test.cpp
  sdfdem_cli_test.cpp)
target_link_libraries(solver_tests PRIVATE sdfdem_run sdfdem_diefill sdfdem_mesh2sdf OpenVDB::openvdb GTest::gtest_main sdfdem_warnings)
target_compile_definitions(solver_tests PRIVATE
  SDFDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SDFDEM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(solver_tests mesh2sdf sdfdem)
if(TARGET sdfdem_parallel AND MPIEXEC_EXECUTABLE)
  # The MPI tests run sdfdem under this mpirun; without MPI they are skipped.
  target_compile_definitions(solver_tests PRIVATE SDFDEM_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  # A probe of the one copy per machine the ranks share (MpiRanks.TheRanksOfAMachine…).
  add_executable(machine_copy_probe machine_copy_probe.cpp)
  target_link_libraries(machine_copy_probe PRIVATE sdfdem_parallel sdfdem_core fmt::fmt
                                           sdfdem_warnings)
  add_dependencies(solver_tests machine_copy_probe)
endif()
gtest_discover_tests(solver_tests DISCOVERY_TIMEOUT 60)

# The pair batches once more at the x86-64 baseline (SSE2), whatever SDFDEM_SIMD chose for the
# solver: batch and scalar law agree bit for bit at both SIMD widths. Header-only code.
add_executable(pair_force_batch_baseline_tests pair_force_batch_test.cpp)
target_link_libraries(pair_force_batch_baseline_tests PRIVATE sdfdem_contact_law GTest::gtest_main sdfdem_warnings)
target_compile_options(pair_force_batch_baseline_tests PRIVATE -ffp-contract=off)
gtest_discover_tests(pair_force_batch_baseline_tests DISCOVERY_TIMEOUT 60 TEST_PREFIX "baseline.")

# STEP and IGES through OpenCASCADE (docs/mesh2sdf.md): solids built with the OpenCASCADE API, written
# with its STEP/IGES writers, converted by mesh2sdf and compared with their analytic distance;
# the gear die's STEP (geometries/make_step.cpp) against its STL. Only in builds that read CAD.
if(SDFDEM_HAVE_OPENCASCADE)
  add_executable(make_step ${PROJECT_SOURCE_DIR}/geometries/make_step.cpp)
  target_link_libraries(make_step PRIVATE sdfdem_opencascade
    TKPrim TKBO TKXDESTEP TKXCAF TKLCAF TKCAF TKCDF sdfdem_warnings)

  add_executable(cad_tests cad_import_test.cpp test_meshes.cpp)
  target_link_libraries(cad_tests PRIVATE sdfdem_mesh2sdf sdfdem_opencascade
    TKPrim TKBO TKBool TKXDESTEP TKXCAF TKLCAF TKCAF TKCDF
    OpenVDB::openvdb GTest::gtest_main sdfdem_warnings)
  target_compile_definitions(cad_tests PRIVATE
    SDFDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SDFDEM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  add_dependencies(cad_tests mesh2sdf sdfcheck make_step)
  gtest_discover_tests(cad_tests DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "${_sdfdem_test_env}")
endif()

# The critical-velocity fit against synthetic sweeps (exact, noisy, Monte Carlo, degenerate).
add_executable(critical_velocity_fit_tests critical_velocity_fit_test.cpp)
target_link_libraries(critical_velocity_fit_tests PRIVATE sdfdem_diefill GTest::gtest_main sdfdem_warnings)
gtest_discover_tests(critical_velocity_fit_tests DISCOVERY_TIMEOUT 60)

# The pictures library: silhouette area and surface profile against known answers, the
# z-buffer, ticks, and PNGs re-read with stb_image.
add_executable(imaging_tests imaging_test.cpp)
target_link_libraries(imaging_tests PRIVATE sdfdem_imaging ${STB_LIBRARY} GTest::gtest_main sdfdem_warnings)
target_include_directories(imaging_tests SYSTEM PRIVATE ${STB_INCLUDE_DIR})
gtest_discover_tests(imaging_tests DISCOVERY_TIMEOUT 60)

# scripts/check-layout on a small project of its own: it must name an upward include and a
# function over the limit (scripts/test runs it on this repository).
add_test(NAME check_layout COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_layout_test.sh ${PROJECT_SOURCE_DIR})

# scripts/check-format in a small repository of its own: it must name an unformatted file and
# --fix must format it (skipped, code 77, under a clang-format other than 14).
add_test(NAME check_format COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_format_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(check_format PROPERTIES SKIP_RETURN_CODE 77)

# The Python package (python/sdfdem) on a small sweep the solver runs here, with Debian's
# python3 (numpy, h5py, matplotlib: scripts/install-deps); skipped (77) without them.
set(SDFDEM_PYTHON /usr/bin/python3 CACHE FILEPATH "The Python with numpy, h5py and matplotlib")
add_test(NAME python_results COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/python_results_test.sh
                                     ${PROJECT_SOURCE_DIR} ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
                                     ${SDFDEM_PYTHON})
set_tests_properties(python_results PROPERTIES SKIP_RETURN_CODE 77)

# ParaView's readers on a small run, and scripts/paraview-view's screenshot; skipped (77)
# without python3-paraview and xvfb (scripts/install-deps --with-paraview).
add_test(NAME paraview_readers COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/paraview_test.sh
                                       ${PROJECT_SOURCE_DIR} ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
                                       ${SDFDEM_PYTHON})
set_tests_properties(paraview_readers PROPERTIES SKIP_RETURN_CODE 77)

# The .deb cpack makes from this build, unpacked into a temporary root and run from there
# (cmake/Packaging.cmake; README.md, "Install").
add_test(NAME package COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package_test.sh ${CMAKE_BINARY_DIR}
                              ${PROJECT_VERSION})
