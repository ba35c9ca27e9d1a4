# sdfdem_scenario: the scenario file (TOML) → plain Scenario data, every key checked.
# toml_section and toml_text are the generic checks of one TOML table; the *_section(s) files
# read the sections; scenario_file.cpp is the outline (parseScenario, loadScenarioFile).
add_library(sdfdem_scenario STATIC
  coarse_grain.cpp
  die_fill_section.cpp
  insertion_sections.cpp
  material_sections.cpp
  scenario_file.cpp
  scenario_names.cpp
  simulation_sections.cpp
  toml_section.cpp
  toml_text.cpp
  wall_sections.cpp)
target_link_libraries(sdfdem_scenario PUBLIC sdfdem_core PRIVATE tomlplusplus::tomlplusplus sdfdem_warnings)
