# Unit tests of rig::solver: deterministic (fixed seeds), each well under a second.
rig_test(solver_tests SOURCES
  paper_table1_test.cpp
  drift_test.cpp
  revisit_drift_test.cpp
  attitude_start_test.cpp
  thermal_test.cpp
  affine_simulated_test.cpp
  robust_test.cpp
  scalar_test.cpp
  refusal_test.cpp
  decomposition_test.cpp
  statistics_test.cpp
  orthogonality_test.cpp
  orthogonality_fit_test.cpp
  attitude_test.cpp
  frame_alignment_test.cpp
  lab_field_test.cpp
  composition_test.cpp
  end_state_test.cpp
  quality_test.cpp
  cross_validation_test.cpp
  prediction_test.cpp
  allan_test.cpp
  LIBS rig::solver
  UNITY_ALONE end_state_test.cpp)  # its contains() is attitude_test.cpp's name too
# The solver's internals (the NLopt driver) are tested through their own headers too.
target_include_directories(solver_tests PRIVATE ${PROJECT_SOURCE_DIR}/solver/src)
