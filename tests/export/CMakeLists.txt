# Exports and the certificate (issue 15): the autopilots' files applied with their own
# formulas, the units, the C headers compiled together, and the certificate's propagation.
rig_test(export_tests
  SOURCES autopilot_export_test.cpp firmware_export_test.cpp certificate_test.cpp
          consumer_load_test.cpp
  LIBS rig::app rig::test_support nlohmann_json::nlohmann_json Eigen3::Eigen
  UNITY_ALONE autopilot_export_test.cpp firmware_export_test.cpp certificate_test.cpp
              consumer_load_test.cpp)
target_include_directories(export_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests/cli)
add_dependencies(export_tests rig)
