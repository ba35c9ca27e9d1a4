# sdfdem_scenario: the scenario file (TOML) → plain Scenario data, every key checked.
add_library(sdfdem_scenario STATIC
  scenario_file.cpp)
target_link_libraries(sdfdem_scenario PUBLIC sdfdem_core PRIVATE tomlplusplus::tomlplusplus sdfdem_warnings)
