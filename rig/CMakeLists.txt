# The `rig` executable: argument parsing, wiring and output only.
configure_file(cli/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/version.h @ONLY)
add_executable(rig
  cli/main.cpp
  cli/exit_codes.cpp
  cli/output.cpp
  cli/table.cpp
  cli/cmd_import.cpp
  cli/cmd_sessions.cpp
  cli/cmd_fit.cpp
  app/session_fit.cpp
  app/orthogonality_file.cpp
  cli/cmd_export.cpp
  cli/report_text.cpp
  cli/report_sections.cpp
  app/export_formats.cpp
  cli/cmd_validate.cpp
  app/rig_options.cpp
  cli/cmd_sim.cpp
  cli/cmd_probe.cpp
  cli/cmd_move.cpp
  cli/progress.cpp
  app/run_support.cpp
  app/shipped_files.cpp
  cli/cmd_run.cpp
  cli/cmd_demo.cpp
)
# Until the application layer is its own library, its files still see the command's headers.
target_include_directories(rig PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include
                           ${CMAKE_CURRENT_SOURCE_DIR}/cli ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(rig PRIVATE rig::db rig::solver rig::drivers rig::procedures CLI11::CLI11
                          nlohmann_json::nlohmann_json
                          tomlplusplus::tomlplusplus)
target_compile_definitions(rig PRIVATE
  RIG_SOURCE_PROCEDURES_DIR="${PROJECT_SOURCE_DIR}/procedures/examples")
rig_target_warnings(rig)
