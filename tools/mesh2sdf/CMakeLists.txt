# mesh2sdf: the library (import, diagnosis, exact narrow band) and a thin CLI over it.
# CGAL and assimp stay inside this directory.
add_library(sdfdem_mesh2sdf STATIC
  mesh_import.cpp
  mesh_diagnosis.cpp
  orientation_repair.cpp
  mesh_preparation.cpp
  self_intersections.cpp
  mesh_distance.cpp
  pseudonormal_sign.cpp
  winding_number.cpp
  leaf_nearest.cpp
  narrow_band.cpp
  mesh2sdf_job.cpp)
target_link_libraries(sdfdem_mesh2sdf
  PUBLIC sdfdem_core sdfdem_sdfgrid Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE assimp::assimp CGAL::CGAL TBB::tbb sdfdem_warnings)

add_executable(mesh2sdf main.cpp)
target_link_libraries(mesh2sdf PRIVATE sdfdem_mesh2sdf CLI11::CLI11 TBB::tbb sdfdem_warnings)
