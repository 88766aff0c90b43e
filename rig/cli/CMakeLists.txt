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
  report_uncertainty.cpp
  report_thermal.cpp
  report_drift.cpp
  run_output.cpp
  batch_run_output.cpp
  turntable_text.cpp
  cmd_help.cpp
  help_pages.cpp
  cmd_import.cpp
  cmd_sessions.cpp
  cmd_fit.cpp
  cmd_fits.cpp
  cmd_export.cpp
  cmd_certificate.cpp
  cmd_design.cpp
  cmd_validate.cpp
  cmd_sim.cpp
  cmd_probe.cpp
  cmd_move.cpp
  cmd_table.cpp
  cmd_run.cpp
  cmd_batch.cpp
  cmd_demo.cpp
  cmd_serve.cpp
  cmd_manage.cpp
  cmd_push.cpp
)
target_include_directories(rig PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(rig PRIVATE rig::app rig::web CLI11::CLI11)
rig_target_warnings(rig)

# The man page and the bash completion, printed by the rig just built from its own command
# definitions (help_pages.h), so that they cannot drift; the man page gzipped as Debian wants.
set(RIG_MAN_PAGE ${CMAKE_BINARY_DIR}/share/man/man1/rig.1)
set(RIG_BASH_COMPLETION ${CMAKE_BINARY_DIR}/share/bash-completion/completions/rig)
add_custom_command(
  OUTPUT ${RIG_MAN_PAGE} ${RIG_MAN_PAGE}.gz ${RIG_BASH_COMPLETION}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/share/man/man1
          ${CMAKE_BINARY_DIR}/share/bash-completion/completions
  COMMAND sh -c "\"$1\" help --man \"$2\" > \"$3\" && gzip -9nc \"$3\" > \"$3.gz\" && \"$1\" help --completion bash > \"$4\""
          rig-help-pages $<TARGET_FILE:rig> ${PROJECT_SOURCE_DIR}/rig/share/rig.1.in
          ${RIG_MAN_PAGE} ${RIG_BASH_COMPLETION}
  DEPENDS rig ${PROJECT_SOURCE_DIR}/rig/share/rig.1.in
  COMMENT "Generating the man page and the bash completion from rig's command definitions"
  VERBATIM)
add_custom_target(rig_help_pages ALL DEPENDS ${RIG_MAN_PAGE}.gz ${RIG_BASH_COMPLETION})
