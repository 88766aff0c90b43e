# The `rig` command driven as a user drives it: the real executable on a temporary database.
rig_test(cli_tests
  SOURCES import_command_test.cpp fit_command_test.cpp export_command_test.cpp
          fit_models_command_test.cpp conventions_test.cpp export_safety_test.cpp
          fits_command_test.cpp schema_v5_test.cpp manage_command_test.cpp
          edge_input_test.cpp hints_command_test.cpp help_pages_test.cpp fit_identity_test.cpp
          fit_memory_test.cpp report_memory_test.cpp
  LIBS rig::test_support nlohmann_json::nlohmann_json Eigen3::Eigen SQLite::SQLite3
  # alone: the first has the contains() of fit_models_command_test.cpp, the second the has() of
  # hints_command_test.cpp
  UNITY_ALONE fits_command_test.cpp help_pages_test.cpp)
target_include_directories(cli_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(cli_tests rig)
# help_pages_test.cpp reads the man page and completion the build generated from rig.
target_compile_definitions(cli_tests PRIVATE
  RIG_MAN_PAGE="${CMAKE_BINARY_DIR}/share/man/man1/rig.1"
  RIG_BASH_COMPLETION="${CMAKE_BINARY_DIR}/share/bash-completion/completions/rig")
add_dependencies(cli_tests rig_help_pages)
