cmake_minimum_required(VERSION 3.22)
project(rig VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(RIG_WERROR "Treat compiler warnings as errors" OFF)
option(RIG_BUILD_TESTS "Build the GoogleTest suite" ON)
option(RIG_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(RIG_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RIG_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang; instruments every target)" OFF)

include(cmake/RigDependencies.cmake)
include(cmake/RigWarnings.cmake)
include(cmake/RigSanitize.cmake)
include(GoogleTest)
include(cmake/RigTesting.cmake)
include(cmake/RigCompileTime.cmake)

add_subdirectory(solver)
add_subdirectory(drivers)
add_subdirectory(procedures)
add_subdirectory(db)
add_subdirectory(plot)
add_subdirectory(rig)

# How the libraries and the command compile (cmake/RigCompileTime.cmake), set here so that each
# folder's CMakeLists stays about its own sources. Unity builds: 24 files a batch, one batch per
# library today (a library that grows past 24 files splits). ALONE: files whose file-local
# names collide with another file's of the same target (kDevice in the Modbus and serial-line
# drivers; on_stop_signal in cmd_sim.cpp and run_output.cpp).
rig_unity(rig_solver 24)
rig_unity(rig_drivers 24 ALONE src/modbus_turntable.cpp src/serial_line_magnetometer.cpp)
rig_unity(rig_procedures 24)
rig_unity(rig_db 24)
rig_unity(rig_plot 24)
rig_unity(rig_app 24)
rig_unity(rig_web 24)
rig_unity(rig 24 ALONE cmd_sim.cpp cmd_serve.cpp)
# The application, its charts and the command line at -O1 (arguments, reports, figures, file
# formats); the maths, the devices, the store and the run engine keep -O2.
rig_front_end(rig_plot rig_app rig_web rig)
include(cmake/RigInstall.cmake)

if(RIG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RIG_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
