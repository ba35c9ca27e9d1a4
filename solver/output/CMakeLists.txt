# sdfdem_output: what a run writes for ParaView, Python and spreadsheets. HDF5 files,
# snapshots + their XDMF, the walls' surfaces, series.csv, and which build wrote them.
add_library(sdfdem_output STATIC
  build_attributes.cpp
  hdf5_file.cpp
  series_file.cpp
  snapshot_contacts.cpp
  snapshot_file.cpp
  wall_surface.cpp)
target_include_directories(sdfdem_output SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
# OpenVDB is public: wall_surface.h takes an openvdb::FloatGrid.
target_link_libraries(sdfdem_output PUBLIC sdfdem_core sdfdem_engine OpenVDB::openvdb ${HDF5_C_LIBRARIES}
                                    nlohmann_json::nlohmann_json
                                    PRIVATE TBB::tbb sdfdem_warnings)
