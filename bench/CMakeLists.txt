# Benchmarks: built in CI so that they keep compiling, never run there (no add_test).
# (bench/serve_load.py, rig serve under load, and bench/serve_heavy.py, under heavy reports, are
# scripts: Python 3, standard library.)
# Figures and the command that made them: docs/benchmarks.md.
add_executable(bench_fit bench_fit.cpp)
target_link_libraries(bench_fit PRIVATE rig::solver benchmark::benchmark)
rig_target_warnings(bench_fit)
# Modbus round trips per second on loopback against the simulator (never run in CI).
add_executable(bench_modbus bench_modbus.cpp)
target_link_libraries(bench_modbus PRIVATE rig::drivers PkgConfig::MODBUS benchmark::benchmark)
rig_target_warnings(bench_modbus)
# The run engine: its own time per step against instant test doubles, and estimated against
# simulated run duration on the in-process simulator (never run in CI).
add_executable(bench_engine bench_engine.cpp)
target_link_libraries(bench_engine PRIVATE rig::procedures rig::db rig::drivers benchmark::benchmark)
target_compile_definitions(bench_engine PRIVATE
  RIG_PROCEDURES_DIR="${PROJECT_SOURCE_DIR}/procedures/examples")
rig_target_warnings(bench_engine)
# shortest-time ordering by size, and its distance from optimal (never run in CI).
add_executable(bench_ordering bench_ordering.cpp)
target_link_libraries(bench_ordering PRIVATE rig::procedures rig::drivers benchmark::benchmark)
target_compile_definitions(bench_ordering PRIVATE
  RIG_DEFAULT_PROFILE="${PROJECT_SOURCE_DIR}/drivers/profiles/default.toml")
rig_target_warnings(bench_ordering)
