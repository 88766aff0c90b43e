# The `rig` command driven as a user drives it: the real executable on a temporary database.
rig_test(cli_tests
  SOURCES import_command_test.cpp fit_command_test.cpp export_command_test.cpp
          fit_models_command_test.cpp conventions_test.cpp export_safety_test.cpp
          fits_command_test.cpp schema_v5_test.cpp manage_command_test.cpp
          edge_input_test.cpp fit_identity_test.cpp
  LIBS rig::test_support nlohmann_json::nlohmann_json Eigen3::Eigen SQLite::SQLite3
  UNITY_ALONE fits_command_test.cpp)  # its contains() is fit_models_command_test.cpp's too
target_include_directories(cli_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(cli_tests rig)
