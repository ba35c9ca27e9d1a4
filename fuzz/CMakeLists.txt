# The fuzz targets (docs/reliability.md, "Fuzzing"): one per reader of outside data. Each is a
# LLVMFuzzerTestOneInput in its own file; a fuzzing build (SDFDEM_FUZZ) links it with libFuzzer
# as fuzz_NAME, the ordinary build with replay_main.cpp as fuzz_replay_NAME, which the test
# suite runs over the seed corpus fuzz/corpus/NAME (every input a crash was ever found with
# stays there).
add_library(sdfdem_fuzz_support STATIC fuzz_scratch.cpp command_line_input.cpp)
target_link_libraries(sdfdem_fuzz_support PUBLIC sdfdem_core PRIVATE sdfdem_warnings)
target_compile_definitions(sdfdem_fuzz_support PRIVATE
  SDFDEM_FUZZ_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")

# The libraries the targets read with, by name: each target links the one it fuzzes, and this
# interface library says which folders fuzz/'s code may include from (scripts/check-layout).
add_library(sdfdem_fuzz_readers INTERFACE)
target_link_libraries(sdfdem_fuzz_readers INTERFACE
  sdfdem_mesh sdfdem_sdfgrid sdfdem_scenario sdfdem_output sdfdem_run sdfdem_mesh2sdf
  sdfdem_sdfcheck sdfdem_program)

set(SDFDEM_FUZZ_TARGETS "" CACHE INTERNAL "")
# sdfdem_fuzz_target(NAME SOURCE LIBRARY [DEFINITION]): fuzz_NAME or fuzz_replay_NAME.
function(sdfdem_fuzz_target name source library)
  if(SDFDEM_FUZZ)
    set(target fuzz_${name})
    add_executable(${target} ${source})
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    set(target fuzz_replay_${name})
    add_executable(${target} ${source} replay_main.cpp)
  endif()
  target_link_libraries(${target} PRIVATE ${library} sdfdem_fuzz_support sdfdem_warnings)
  if(ARGC GREATER 3)
    target_compile_definitions(${target} PRIVATE ${ARGV3})
  endif()
  set(SDFDEM_FUZZ_TARGETS ${SDFDEM_FUZZ_TARGETS} ${name} CACHE INTERNAL "")
endfunction()

foreach(format stl obj ply off gltf glb 3mf step igs)
  sdfdem_fuzz_target(mesh_${format} mesh_import_fuzz.cpp sdfdem_mesh
                     SDFDEM_FUZZ_EXTENSION=".${format}")
endforeach()
sdfdem_fuzz_target(grid_file grid_file_fuzz.cpp sdfdem_sdfgrid)
sdfdem_fuzz_target(scenario scenario_fuzz.cpp sdfdem_scenario)
sdfdem_fuzz_target(checkpoint checkpoint_fuzz.cpp sdfdem_run)
sdfdem_fuzz_target(snapshot snapshot_fuzz.cpp sdfdem_output)
sdfdem_fuzz_target(cli_mesh2sdf mesh2sdf_command_line_fuzz.cpp sdfdem_mesh2sdf)
sdfdem_fuzz_target(cli_sdfcheck sdfcheck_command_line_fuzz.cpp sdfdem_sdfcheck)
sdfdem_fuzz_target(cli_sdfdem sdfdem_command_line_fuzz.cpp sdfdem_program)

if(NOT SDFDEM_FUZZ AND SDFDEM_BUILD_TESTS)
  foreach(name IN LISTS SDFDEM_FUZZ_TARGETS)
    add_test(NAME fuzz_replay_${name}
             COMMAND fuzz_replay_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  endforeach()
endif()
