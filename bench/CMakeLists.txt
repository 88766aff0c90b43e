# Benchmarks: built in CI so that they keep compiling, never run there (no add_test).
# Figures and the command that made them: docs/benchmarks.md.
add_executable(bench_fit bench_fit.cpp)
target_link_libraries(bench_fit PRIVATE rig::solver benchmark::benchmark)
rig_target_warnings(bench_fit)
# Modbus round trips per second on loopback against the simulator (never run in CI).
add_executable(bench_modbus bench_modbus.cpp)
target_link_libraries(bench_modbus PRIVATE rig::drivers PkgConfig::MODBUS benchmark::benchmark)
rig_target_warnings(bench_modbus)
