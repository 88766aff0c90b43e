# The HTML report in a real browser: Debian's chromium, headless (no mock of a browser). Each
# test skips, and only skips, when chromium is not installed; CI installs it.
rig_test(browser_tests SOURCES report_browser_test.cpp LIBS rig::app rig::test_support)
target_compile_definitions(browser_tests PRIVATE
  RIG_PROCEDURES_DIR="${PROJECT_SOURCE_DIR}/procedures/examples")
