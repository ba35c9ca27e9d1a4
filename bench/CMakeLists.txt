# Benchmark helpers; the benchmarks themselves are the scripts in this directory.
add_executable(grid_error grid_error.cpp)
target_link_libraries(grid_error PRIVATE sdfdem_mesh sdfdem_sdfgrid CLI11::CLI11 TBB::tbb sdfdem_warnings)

# The measurements of bench/coarse_grain/run (docs/coarse_grain.md, "Validation").
add_executable(coarse_grain_measure coarse_grain/coarse_grain_measure.cpp)
target_link_libraries(coarse_grain_measure PRIVATE sdfdem_output sdfdem_imaging sdfdem_core
                      CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt sdfdem_warnings)

# bench/diefill and bench/wall_complexity: spheres in the die at the end, or a settled bed.
add_executable(diefill_snapshot diefill/diefill_snapshot.cpp)
target_link_libraries(diefill_snapshot PRIVATE sdfdem_output sdfdem_core CLI11::CLI11 fmt::fmt
                      sdfdem_warnings)

# bench/cohesion and the suction fill (docs/diefill.md): several sweeps on one plot, with fits.
add_executable(sweep_compare diefill/sweep_compare.cpp)
target_link_libraries(sweep_compare PRIVATE sdfdem_diefill sdfdem_imaging CLI11::CLI11 fmt::fmt
                      sdfdem_warnings)

# bench/scaling: the halo exchange's own latency and rate between two ranks of this machine.
if(TARGET sdfdem_parallel)
  add_executable(exchange_probe scaling/exchange_probe.cpp)
  target_link_libraries(exchange_probe PRIVATE sdfdem_parallel CLI11::CLI11 sdfdem_warnings)
endif()
