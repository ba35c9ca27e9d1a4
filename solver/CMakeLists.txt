# The DEM solver (DESIGN.md, "Solver"): OpenVDB/NanoVDB, Eigen, HDF5, TBB — never CGAL or assimp.
#
# Three libraries so that each can be built and tested alone:
#   sdfdem_scenario   the scenario file (TOML) → plain Scenario data
#   sdfdem_solver_io  HDF5 files, snapshots + XDMF, wall surfaces for ParaView
#   sdfdem_solver     the physics and the run loop; the `sdfdem` program is a thin main over it
add_library(sdfdem_scenario STATIC
  scenario_file.cpp)
target_link_libraries(sdfdem_scenario PUBLIC sdfdem_core PRIVATE tomlplusplus::tomlplusplus sdfdem_warnings)

add_library(sdfdem_solver_io STATIC
  hdf5_file.cpp
  snapshot_file.cpp
  wall_surface.cpp)
target_include_directories(sdfdem_solver_io SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
# OpenVDB is public: wall_surface.h takes an openvdb::FloatGrid.
target_link_libraries(sdfdem_solver_io PUBLIC sdfdem_core OpenVDB::openvdb ${HDF5_C_LIBRARIES}
                                       PRIVATE TBB::tbb sdfdem_warnings)

# The critical-velocity law of die filling fitted to a sweep of runs: v_c, n and their errors.
add_library(sdfdem_fit STATIC critical_velocity_fit.cpp)
target_link_libraries(sdfdem_fit PUBLIC sdfdem_core Eigen3::Eigen PRIVATE sdfdem_warnings)

add_library(sdfdem_solver STATIC
  block_scheduler.cpp
  checkpoint.cpp
  contact_table.cpp
  crease_planes.cpp
  die_fill.cpp
  die_fill_fields.cpp
  die_fill_pictures.cpp
  die_fill_record.cpp
  insertion.cpp
  neighbor_list.cpp
  particles.cpp
  overlap_record.cpp
  run_job.cpp
  series_file.cpp
  simulation.cpp
  spatial_order.cpp
  sweep_job.cpp
  time_step_check.cpp
  wall.cpp
  wall_contact_list.cpp
  wall_motion.cpp
  wall_shape.cpp)
target_link_libraries(sdfdem_solver PUBLIC sdfdem_scenario sdfdem_solver_io sdfdem_sdfgrid sdfdem_fit
                                    sdfdem_imaging
                                    Eigen3::Eigen TBB::tbb nlohmann_json::nlohmann_json
                                    sdfdem_simd
                                    PRIVATE OpenVDB::openvdb sdfdem_warnings)

add_executable(sdfdem main.cpp)
target_link_libraries(sdfdem PRIVATE sdfdem_solver CLI11::CLI11 sdfdem_warnings)

