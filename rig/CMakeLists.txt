# The `rig` executable: argument parsing, wiring and output only.
configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/version.h @ONLY)
add_executable(rig
  main.cpp
  exit_codes.cpp
  output.cpp
  table.cpp
  cmd_import.cpp
  cmd_sessions.cpp
  cmd_fit.cpp
  session_fit.cpp
  orthogonality_file.cpp
  cmd_export.cpp
  report_text.cpp
  report_sections.cpp
  export_formats.cpp
  text_escape.cpp
  output_file.cpp
  cmd_validate.cpp
  rig_options.cpp
  cmd_sim.cpp
  cmd_probe.cpp
  cmd_move.cpp
  progress.cpp
  run_support.cpp
  shipped_files.cpp
  cmd_run.cpp
  cmd_demo.cpp
)
target_include_directories(rig PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(rig PRIVATE rig::db rig::solver rig::drivers rig::procedures CLI11::CLI11
                          nlohmann_json::nlohmann_json
                          tomlplusplus::tomlplusplus)
target_compile_definitions(rig PRIVATE
  RIG_SOURCE_PROCEDURES_DIR="${PROJECT_SOURCE_DIR}/procedures/examples")
rig_target_warnings(rig)
