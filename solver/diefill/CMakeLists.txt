# sdfdem_diefill: the die-fill job. Its phases and measurements (mass in the die, δ, bulk
# density, projected area, PIV field, fill maps), their record and pictures, what a run does for
# them after each step (the observer), and the sweep over shoe speeds with the
# critical-velocity fit.
add_library(sdfdem_diefill STATIC
  critical_velocity_fit.cpp
  die_fill.cpp
  die_opening_check.cpp
  die_fill_observer.cpp
  die_fill_fields.cpp
  die_fill_pictures.cpp
  die_fill_record.cpp
  sweep_job.cpp
  sweep_report.cpp)
target_link_libraries(sdfdem_diefill PUBLIC sdfdem_core sdfdem_engine sdfdem_output Eigen3::Eigen
                                     PRIVATE sdfdem_imaging sdfdem_warnings)
