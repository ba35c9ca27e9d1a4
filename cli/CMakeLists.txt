# sdfdem_cli: the front door every sdfdem program shares. The common flags (--version,
# --threads, --quiet), the numeric flags checked, and the mapping of the error
# tiers (core/error.h) and stop signals (core/stop_signal.h) to exit codes.
add_library(sdfdem_cli STATIC
  exit_code.cpp
  number_checks.cpp
  program_front.cpp)
target_link_libraries(sdfdem_cli PUBLIC sdfdem_core CLI11::CLI11 TBB::tbb PRIVATE sdfdem_warnings)
