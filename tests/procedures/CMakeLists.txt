# tests for procedures: parsing, validation, generators, the motion model, ordering, planning;
# and `rig validate` run as a user runs it (a separate executable: it needs the rig binary).
set(RIG_PROCEDURE_TEST_DEFINITIONS
  RIG_PROCEDURE_EXAMPLES="${PROJECT_SOURCE_DIR}/procedures/examples"
  RIG_DEFAULT_PROFILE="${PROJECT_SOURCE_DIR}/drivers/profiles/default.toml"
  RIG_PLC_PROFILE="${PROJECT_SOURCE_DIR}/drivers/profiles/plc-coils.toml")

rig_test(procedures_tests
  SOURCES
    parse_test.cpp
    motion_test.cpp
    ordering_test.cpp
    generators_test.cpp
    plan_test.cpp
    revisits_test.cpp
    plane_scan_test.cpp
    design_test.cpp
    phase_order_test.cpp
  LIBS rig::procedures)
target_compile_definitions(procedures_tests PRIVATE ${RIG_PROCEDURE_TEST_DEFINITIONS})

rig_test(procedures_cli_tests
  SOURCES validate_command_test.cpp design_command_test.cpp batch_validate_test.cpp
  LIBS rig::procedures rig::test_support nlohmann_json::nlohmann_json)
target_compile_definitions(procedures_cli_tests PRIVATE ${RIG_PROCEDURE_TEST_DEFINITIONS})
add_dependencies(procedures_cli_tests rig)
