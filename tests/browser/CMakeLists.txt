# The HTML report and the certificate in a real browser: Debian's chromium, headless (no mock
# of a browser). Each test skips, and only skips, when chromium is not installed; CI installs it.
rig_test(browser_tests SOURCES report_browser_test.cpp certificate_browser_test.cpp
  LIBS rig::app rig::test_support
  UNITY_ALONE certificate_browser_test.cpp)
target_compile_definitions(browser_tests PRIVATE
  RIG_PROCEDURES_DIR="${PROJECT_SOURCE_DIR}/procedures/examples")
