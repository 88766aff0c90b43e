# rig_test(name SOURCES a.cpp ... LIBS rig::x ... [UNITY_ALONE a.cpp ...]): one GoogleTest
# executable, registered with CTest test by test. Test data is found through RIG_TEST_DATA_DIR;
# tests never touch ../shared. Built as one unity batch at RIG_FRONT_END_OPTIMIZATION
# (cmake/RigCompileTime.cmake; the libraries under test keep their -O2); UNITY_ALONE: sources
# whose file-local names collide with another's of the same executable.
function(rig_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;UNITY_ALONE" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    RIG_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
    RIG_BINARY="$<TARGET_FILE:rig>")
  rig_target_warnings(${name})
  rig_unity(${name} 24 ALONE ${ARG_UNITY_ALONE})
  rig_front_end(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
endfunction()
