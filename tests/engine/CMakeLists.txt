# The run engine against the simulator over Modbus TCP on loopback, and `rig run`/`rig resume`
# as processes.
rig_test(engine_tests
  SOURCES run_engine_test.cpp run_command_test.cpp calibration_models_test.cpp
          run_signals_test.cpp run_progress_test.cpp
          shipped_tables_test.cpp fault_matrix_test.cpp console_test.cpp batch_run_test.cpp batch_fit_test.cpp
          batch_mounting_test.cpp
          batch_command_test.cpp reference_logging_test.cpp
          temperature_run_test.cpp set_aside_test.cpp per_attitude_run_test.cpp
  LIBS rig::procedures rig::db rig::drivers rig::test_support nlohmann_json::nlohmann_json
  # Each has run_command_test.cpp's kRig.
  UNITY_ALONE shipped_tables_test.cpp run_signals_test.cpp fault_matrix_test.cpp console_test.cpp
              batch_command_test.cpp)
target_include_directories(engine_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(engine_tests PRIVATE
  RIG_PROCEDURES_DIR="${PROJECT_SOURCE_DIR}/procedures/examples"
  RIG_PROFILES_DIR="${PROJECT_SOURCE_DIR}/drivers/profiles")
add_dependencies(engine_tests rig)
