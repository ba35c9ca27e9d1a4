# sdfdem_cli: the front door every sdfdem program shares. The common flags (--version,
# --threads, --quiet), the thread count checked in one place, and the mapping of the error
# tiers (core/error.h) and stop signals (core/stop_signal.h) to exit codes.
add_library(sdfdem_cli STATIC
  exit_code.cpp
  program_front.cpp
  thread_count.cpp)
target_link_libraries(sdfdem_cli PUBLIC sdfdem_core CLI11::CLI11 TBB::tbb PRIVATE sdfdem_warnings)
