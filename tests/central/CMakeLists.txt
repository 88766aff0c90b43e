# The central PostgreSQL store (issue 16): each test starts a throwaway cluster of its own
# (initdb and pg_ctl, on a Unix socket in a temporary folder) and pushes and reads through the
# real `rig` executable and the real Store.
rig_test(central_tests
  SOURCES push_test.cpp push_bytes_test.cpp central_read_test.cpp concurrency_test.cpp central_schema_test.cpp
  LIBS rig::app rig::test_support PkgConfig::HTTPLIB nlohmann_json::nlohmann_json
  UNITY_ALONE central_read_test.cpp)  # httplib.h and Eigen do not share a unit
target_include_directories(central_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(central_tests rig)
