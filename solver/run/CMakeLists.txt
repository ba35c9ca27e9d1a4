# sdfdem_run: a run from its scenario to its outputs. The step loop, checkpoints and restart,
# the overlap report and the summary.
add_library(sdfdem_run STATIC
  checkpoint.cpp
  overlap_record.cpp
  run_job.cpp
  run_report.cpp)
target_link_libraries(sdfdem_run PUBLIC sdfdem_core sdfdem_scenario sdfdem_engine sdfdem_output
                                 sdfdem_diefill sdfdem_sdfgrid nlohmann_json::nlohmann_json
                                 PRIVATE OpenVDB::openvdb sdfdem_warnings)
