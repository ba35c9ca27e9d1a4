# sdfdem_sdfgrid: the .vdb file contract (docs/grid-contract.md): read/write named level-set
# FloatGrids with the sdf_ metadata, validation on load, and the thin walls and narrow openings
# of a grid (thin_features.h), which mesh2sdf records and sdfcheck reports. OpenVDB only.
add_library(sdfdem_sdfgrid STATIC
  foreign_grid_probe.cpp
  grid_contract.cpp
  grid_io.cpp
  grid_validation.cpp
  thin_features.cpp)
target_link_libraries(sdfdem_sdfgrid PUBLIC sdfdem_core OpenVDB::openvdb TBB::tbb Eigen3::Eigen
                                     PRIVATE sdfdem_warnings)
