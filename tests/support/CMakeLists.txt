# Helpers shared by the tests: running a program and capturing its output, temp dirs.
add_library(rig_test_support STATIC process.cpp pg_cluster.cpp)
add_library(rig::test_support ALIAS rig_test_support)
target_include_directories(rig_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
rig_target_warnings(rig_test_support)
