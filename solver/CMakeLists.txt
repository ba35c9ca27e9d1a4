# The DEM solver (docs/design.md): OpenVDB/NanoVDB, Eigen, HDF5, TBB — never CGAL or assimp.
# One library per folder, each with the dependencies it needs and no more:
#   scenario/  the scenario file (TOML) → plain Scenario data
#   engine/    the physics: particles, contacts, neighbour lists, walls, integration, insertion
#   output/    HDF5 files, snapshots + XDMF, wall surfaces for ParaView, series.csv
#   diefill/   the die-fill job: phases, measurements, pictures, the sweep and its fit
#   run/       the run loop, checkpoints and restart, the summary
#   parallel/  MPI: the ranks a run is shared between (only when MPI is found)
# and the `sdfdem` program, a thin main over run/ and diefill/.
add_subdirectory(scenario)
add_subdirectory(engine)
add_subdirectory(output)
add_subdirectory(diefill)
add_subdirectory(run)
if(MPI_C_FOUND)
  add_subdirectory(parallel)
endif()

# sdfdem_program: the command line (subcommands and flags), which main.cpp and fuzz/ share.
add_library(sdfdem_program STATIC sdfdem_command_line.cpp)
target_link_libraries(sdfdem_program PUBLIC sdfdem_run sdfdem_diefill sdfdem_cli
                                     PRIVATE sdfdem_warnings)

add_executable(sdfdem main.cpp)
target_link_libraries(sdfdem PRIVATE sdfdem_program sdfdem_warnings)
if(TARGET sdfdem_parallel)
  target_link_libraries(sdfdem PRIVATE sdfdem_parallel)
endif()
