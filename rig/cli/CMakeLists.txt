# The `rig` executable: argument parsing, calling rig::app, and output only.
configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/version.h @ONLY)
add_executable(rig
  main.cpp
  command.cpp
  suggest.cpp
  exit_codes.cpp
  output.cpp
  table.cpp
  report_text.cpp
  report_sections.cpp
  run_output.cpp
  turntable_text.cpp
  cmd_help.cpp
  cmd_import.cpp
  cmd_sessions.cpp
  cmd_fit.cpp
  cmd_fits.cpp
  cmd_export.cpp
  cmd_certificate.cpp
  cmd_validate.cpp
  cmd_sim.cpp
  cmd_probe.cpp
  cmd_move.cpp
  cmd_table.cpp
  cmd_run.cpp
  cmd_demo.cpp
  cmd_serve.cpp
  cmd_manage.cpp
  cmd_push.cpp
)
target_include_directories(rig PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(rig PRIVATE rig::app rig::web CLI11::CLI11)
rig_target_warnings(rig)
