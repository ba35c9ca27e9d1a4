# sdfcheck: the checks (library) and a thin CLI. Mesh import and exact distances come from
# sdfdem_mesh (mesh/), the library mesh2sdf uses too; pictures from sdfdem_imaging (canvas, text, colour bar, axes, PNG).
add_library(sdfdem_sdfcheck STATIC
  level_set_checks.cpp
  mesh_comparison.cpp
  slice_image.cpp
  mesh_reference.cpp
  fitness_checks.cpp
  mesh_checks.cpp
  sdfcheck_table.cpp
  sdfcheck_report.cpp
  sdfcheck_job.cpp
  sdfcheck_command_line.cpp)
target_link_libraries(sdfdem_sdfcheck
  PUBLIC sdfdem_cli sdfdem_mesh sdfdem_sdfgrid nlohmann_json::nlohmann_json
  PRIVATE sdfdem_imaging TBB::tbb sdfdem_warnings)

add_executable(sdfcheck main.cpp)
target_link_libraries(sdfcheck PRIVATE sdfdem_sdfcheck sdfdem_warnings)
