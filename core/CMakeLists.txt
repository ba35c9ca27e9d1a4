# sdfdem_core: what every sdfdem program shares and that needs no heavy library:
# the error tiers, length quantities ("1.5mm", "4vox"), atomic output files, the check that no
# output destroys an input (output_paths.h), memory sizes, progress and the stop signals it
# polls, thread counts.
add_library(sdfdem_core STATIC
  atomic_file.cpp
  error.cpp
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
