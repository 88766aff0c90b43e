# tests for drivers: codec, profiles, drivers against the in-process simulator, `rig sim`.
rig_test(drivers_tests
  SOURCES
    register_codec_test.cpp
    profile_test.cpp
    kinematics_test.cpp
    sim_model_test.cpp
    sim_drivers_test.cpp
    serial_line_test.cpp
    mbpoll_test.cpp
    rig_sim_process_test.cpp
    modbus_rtu_test.cpp
    toml_guard_test.cpp
    stop_test.cpp
    watchdog_test.cpp
    command_log_test.cpp
    plc_coils_test.cpp
    batch_sim_test.cpp
    magnetometer_bus_test.cpp
    slot_ports_test.cpp
    lab_drift_test.cpp
    thermal_test.cpp
  LIBS rig::drivers rig::test_support PkgConfig::MODBUS
  # Their Pty and kFarAway are serial_line_test.cpp's and stop_test.cpp's names too.
  UNITY_ALONE modbus_rtu_test.cpp watchdog_test.cpp)
target_compile_definitions(drivers_tests PRIVATE
  RIG_PROFILES_DIR="${PROJECT_SOURCE_DIR}/drivers/profiles")
