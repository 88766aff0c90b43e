# rig::procedures: procedure files, validation and planning (attitude generators, the motion
# model, ordering, estimates), and the run engine. Depends on drivers, solver (and db for the
# engine): DESIGN.md "Modules".
add_library(rig_procedures
  src/procedure.cpp
  src/toml_fields.cpp
  src/parse_procedure.cpp
  src/parse_attitudes.cpp
  src/parse_acceptance.cpp
  src/parse_temperature.cpp
  src/parse_drift.cpp
  src/revisits.cpp
  src/generators.cpp
  src/direction_solver.cpp
  src/plane_scan.cpp
  src/motion.cpp
  src/ordering.cpp
  src/ordering_exact.cpp
  src/ordering_local_search.cpp
  src/design.cpp
  src/design_check.cpp
  src/design_search.cpp
  src/scan_design_check.cpp
  src/phase_order.cpp
  src/design_order.cpp
  src/plan.cpp
  src/fixture_switch.cpp
  src/batch_timing.cpp
  src/sampling.cpp
  src/batch_sampling.cpp
  src/run_engine.cpp
  src/run_phases.cpp
  src/reference_logging.cpp
  src/soak.cpp
  src/temperature_points.cpp
)
add_library(rig::procedures ALIAS rig_procedures)
target_include_directories(rig_procedures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                          PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(rig_procedures PUBLIC rig::drivers rig::solver rig::db Eigen3::Eigen
                                     PRIVATE tomlplusplus::tomlplusplus)
rig_target_warnings(rig_procedures)

# The example procedures ship next to the binaries (build/share/rig/procedures/), where
# `rig demo` looks first.
file(GLOB RIG_EXAMPLE_PROCEDURES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/examples/*.toml)
foreach(example ${RIG_EXAMPLE_PROCEDURES})
  get_filename_component(example_name ${example} NAME)
  configure_file(${example} ${CMAKE_BINARY_DIR}/share/rig/procedures/${example_name} COPYONLY)
endforeach()
