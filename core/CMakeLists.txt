# sdfdem_core: what every sdfdem program shares and that needs no heavy library:
# the error tiers, length quantities ("1.5mm", "4vox"), atomic output files, the check that no
# output destroys an input (output_paths.h), memory sizes, progress and the stop signals it
# polls, thread counts, whether an MPI launcher started several copies (launcher_processes.h),
# and which build a program is (build_info.h).
add_library(sdfdem_core STATIC
  atomic_file.cpp
  build_info.cpp
  error.cpp
  launcher_processes.cpp
  length_spec.cpp
  memory_size.cpp
  output_paths.cpp
  progress.cpp
  sha256.cpp
  stop_signal.cpp
  thread_count.cpp)
target_include_directories(sdfdem_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sdfdem_core PUBLIC fmt::fmt PRIVATE OpenSSL::Crypto sdfdem_warnings)
target_compile_definitions(sdfdem_core PUBLIC SDFDEM_VERSION="${PROJECT_VERSION}")

# The git commit of the sources, looked up at every build; build_commit.h changes (and
# build_info.cpp is compiled again) only when the commit does.
set(_sdfdem_commit_header ${CMAKE_CURRENT_BINARY_DIR}/generated/build_commit.h)
add_custom_target(sdfdem_build_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${_sdfdem_commit_header}
          -P ${PROJECT_SOURCE_DIR}/cmake/BuildCommit.cmake
  BYPRODUCTS ${_sdfdem_commit_header}
  COMMENT "Looking up the git commit")
add_dependencies(sdfdem_core sdfdem_build_commit)
target_include_directories(sdfdem_core PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
