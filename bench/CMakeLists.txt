# Benchmark helpers; the benchmarks themselves are the scripts in this directory.
add_executable(grid_error grid_error.cpp)
target_link_libraries(grid_error PRIVATE sdfdem_mesh sdfdem_sdfgrid CLI11::CLI11 TBB::tbb sdfdem_warnings)
