# sdfdem_run: a run from its scenario to its outputs. The resolved inputs, the step loop, the
# output files and when they are due, checkpoints and restart, the overlap report, the progress
# text and the summary.
add_library(sdfdem_run STATIC
  checkpoint.cpp
  output_cadence.cpp
  overlap_record.cpp
  run_config.cpp
  run_job.cpp
  run_memory.cpp
  run_outputs.cpp
  run_progress.cpp
  run_report.cpp
  run_summary.cpp)
target_link_libraries(sdfdem_run PUBLIC sdfdem_core sdfdem_scenario sdfdem_engine sdfdem_output
                                 sdfdem_diefill sdfdem_sdfgrid nlohmann_json::nlohmann_json
                                 PRIVATE OpenVDB::openvdb sdfdem_warnings)
