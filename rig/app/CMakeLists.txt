# rig::app: fit a session, run and resume a procedure, the report model, exports. Prints
# nothing and never exits: the front ends (rig/cli, later rig/web) do.
add_library(rig_app STATIC
  profiles.cpp
  store_access.cpp
  files.cpp
  shipped_files.cpp
  orthogonality_file.cpp
  session_fit.cpp
  fit_request.cpp
  fit_verdict.cpp
  fits.cpp
  report.cpp
  report_html.cpp
  html.cpp
  session_admin.cpp
  compare.cpp
  iso_time.cpp
  live.cpp
  export_formats.cpp
  push.cpp
  export_common.cpp
  export_options.cpp
  autopilot_export.cpp
  ardupilot_rotations.cpp
  px4_thresholds.cpp
  certificate.cpp
  certificate_html.cpp
  digest.cpp
  text_escape.cpp
  sessions.cpp
  validate.cpp
  process.cpp
  run.cpp
  demo.cpp
  import.cpp
  probe.cpp
  turntable_actions.cpp
)
add_library(rig::app ALIAS rig_app)
target_include_directories(rig_app PUBLIC ${PROJECT_SOURCE_DIR}/rig/include
                                   PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rig_app
  PUBLIC rig::db rig::solver rig::drivers rig::procedures nlohmann_json::nlohmann_json
  PRIVATE tomlplusplus::tomlplusplus rig::plot OpenSSL::Crypto)
target_compile_definitions(rig_app PRIVATE
  RIG_SOURCE_PROCEDURES_DIR="${PROJECT_SOURCE_DIR}/procedures/examples")
rig_target_warnings(rig_app)
