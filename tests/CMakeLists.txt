# One <module>_test.cpp per module (GoogleTest), plus CLI tests that run the programs.
set(SDFDEM_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
add_executable(sdfdem_tests
  test_meshes.cpp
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
