# mesh2sdf: the exact narrow band over a mesh (sdfdem_mesh) written as a level-set grid
# (sdfdem_sdfgrid), and a thin CLI over it.
add_library(sdfdem_mesh2sdf STATIC
  narrow_band.cpp
  memory_limit.cpp
  mesh2sdf_settings.cpp
  sign_choice.cpp
  grid_metadata.cpp
  opening_measurement.cpp
  mesh2sdf_summary.cpp
  mesh2sdf_report.cpp
  mesh2sdf_job.cpp
  mesh2sdf_command_line.cpp)
target_link_libraries(sdfdem_mesh2sdf
  PUBLIC sdfdem_core sdfdem_cli sdfdem_mesh sdfdem_sdfgrid Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE TBB::tbb sdfdem_warnings)

add_executable(mesh2sdf main.cpp)
target_link_libraries(mesh2sdf PRIVATE sdfdem_mesh2sdf sdfdem_warnings)
