# rig::drivers: device interfaces, rig profiles, Modbus and serial-line drivers, the simulator.
# Depends on nothing of ours (DESIGN.md).
# libmodbus: PkgConfig::MODBUS, found in cmake/RigDependencies.cmake.

add_library(rig_drivers
  src/errors.cpp
  src/toml_guard.cpp
  src/toml_messages.cpp
  src/register_codec.cpp
  src/kinematics.cpp
  src/profile.cpp
  src/profile_keys.cpp
  src/profile_connection.cpp
  src/profile_status.cpp
  src/profile_turntable.cpp
  src/profile_sensor.cpp
  src/profile_magnetometers.cpp
  src/profile_reference.cpp
  src/profile_chamber.cpp
  src/devices.cpp
  src/modbus_connection.cpp
  src/modbus_turntable.cpp
  src/modbus_magnetometer.cpp
  src/magnetometer_read.cpp
  src/magnetometer_bus.cpp
  src/reference_magnetometer.cpp
  src/modbus_fixture.cpp
  src/modbus_chamber.cpp
  src/heartbeat.cpp
  src/serial_line_magnetometer.cpp
  src/sim/truth.cpp
  src/sim/axis_motion.cpp
  src/sim/sim_rig.cpp
  src/sim/sensor_slots.cpp
  src/sim/slot_ports.cpp
  src/sim/thermal_chamber.cpp
  src/sim/fault_plan.cpp
  src/sim/command_log.cpp
  src/sim/simulator.cpp
  src/sim/lab_drift.cpp
)
add_library(rig::drivers ALIAS rig_drivers)
target_include_directories(rig_drivers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                       PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(rig_drivers PUBLIC Eigen3::Eigen
                                  PRIVATE PkgConfig::MODBUS tomlplusplus::tomlplusplus
                                          Threads::Threads)
rig_target_warnings(rig_drivers)

# The shipped default profile: copied next to the binaries (build/share/rig/default.toml), where
# default_profile_path() looks first; the source copy is the fallback.
set(RIG_DEFAULT_PROFILE_SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/profiles/default.toml)
configure_file(${RIG_DEFAULT_PROFILE_SOURCE} ${CMAKE_BINARY_DIR}/share/rig/default.toml COPYONLY)
target_compile_definitions(rig_drivers PRIVATE
  RIG_SOURCE_DEFAULT_PROFILE="${RIG_DEFAULT_PROFILE_SOURCE}")
# The other shipped profiles (a command-word table, a PLC-driven one), beside it for
# `rig sim --rig`.
foreach(profile command-word plc-coils)
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/profiles/${profile}.toml
                 ${CMAKE_BINARY_DIR}/share/rig/${profile}.toml COPYONLY)
endforeach()
