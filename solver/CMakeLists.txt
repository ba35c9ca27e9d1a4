# The DEM solver (docs/design.md): OpenVDB/NanoVDB, Eigen, HDF5, TBB — never CGAL or assimp.
# One library per folder, each with the dependencies it needs and no more:
#   scenario/  the scenario file (TOML) → plain Scenario data
#   engine/    the physics: particles, contacts, neighbour lists, walls, integration, insertion
#   output/    HDF5 files, snapshots + XDMF, wall surfaces for ParaView, series.csv
#   diefill/   the die-fill job: phases, measurements, pictures, the sweep and its fit
#   run/       the run loop, checkpoints and restart, the summary
# and the `sdfdem` program, a thin main over run/ and diefill/.
add_subdirectory(scenario)
add_subdirectory(engine)
add_subdirectory(output)
add_subdirectory(diefill)
add_subdirectory(run)

add_executable(sdfdem main.cpp)
target_link_libraries(sdfdem PRIVATE sdfdem_run sdfdem_diefill sdfdem_cli sdfdem_warnings)
