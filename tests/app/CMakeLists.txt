# rig::app called as the front ends call it: no process, no terminal.
rig_test(app_tests
  SOURCES store_access_test.cpp files_test.cpp fit_test.cpp sessions_test.cpp run_test.cpp
          lease_test.cpp report_html_test.cpp report_scale_test.cpp report_stream_test.cpp
          report_visit_test.cpp which_fit_test.cpp display_text_test.cpp batch_review_test.cpp
          drift_fit_test.cpp uncertainty_test.cpp fit_summary_test.cpp thermal_fit_test.cpp
          thermal_export_test.cpp revisit_fit_test.cpp drift_record_test.cpp
  LIBS rig::app rig::test_support rig::plot  # rig::plot: report_density.h, under report_summary.h
  UNITY_ALONE lease_test.cpp)  # its kQuick6 and kSpeed are run_test.cpp's names too
# fit_summary_test.cpp: rig/app's private review/report_summary.h, the summary made from the store.
target_include_directories(app_tests PRIVATE ${PROJECT_SOURCE_DIR}/rig/app)
target_compile_definitions(app_tests PRIVATE
  RIG_PROCEDURES_DIR="${PROJECT_SOURCE_DIR}/procedures/examples")
