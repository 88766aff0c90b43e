# rig::solver: models, fitting and evaluation statistics. Pure maths: no I/O.
add_library(rig_solver
  src/reading.cpp
  src/reading_columns.cpp
  src/statistics.cpp
  src/options.cpp
  src/fit.cpp
  src/fit_data.cpp
  src/evaluate.cpp
  src/cross_validation.cpp
  src/lbfgs.cpp
  src/affine_linear.cpp
  src/affine.cpp
  src/scalar_start.cpp
  src/scalar.cpp
  src/coverage.cpp
  src/coverage_public.cpp
  src/orthogonality.cpp
  src/orthogonality_fit.cpp
  src/attitude.cpp
  src/attitude_start.cpp
  src/frame_alignment.cpp
  src/lab_field.cpp
  src/composition.cpp
  src/quality.cpp
  src/prediction.cpp
  src/prediction_achieved.cpp
  src/allan.cpp
  src/drift.cpp
  src/reference_smoothing.cpp
  src/revisit_drift.cpp
  src/thermal.cpp
  src/thermal_fit.cpp
  src/thermal_total.cpp
)
add_library(rig::solver ALIAS rig_solver)
target_include_directories(rig_solver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                      PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(rig_solver PUBLIC Eigen3::Eigen PRIVATE NLopt::nlopt_cxx)
rig_target_warnings(rig_solver)
