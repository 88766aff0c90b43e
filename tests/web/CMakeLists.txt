# rig serve: the server on a free port of 127.0.0.1 inside the test, asked through cpp-httplib's
# client, over a database made by the real import, fit and run code; the pages in headless
# chromium (skipped, and only skipped, when it is not installed).
find_package(ZLIB REQUIRED)  # the screenshots' pixels (png_pixels.h); httplib needs zlib anyway
rig_test(web_tests
  SOURCES server_test.cpp api_test.cpp pages_test.cpp edit_test.cpp pages_browser_test.cpp
          serve_process_test.cpp compare_test.cpp live_test.cpp connections_test.cpp
          review_actions_test.cpp review_browser_test.cpp heavy_requests_test.cpp
          batch_page_test.cpp
  LIBS rig::web rig::app rig::test_support PkgConfig::HTTPLIB ZLIB::ZLIB)
target_include_directories(web_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(web_tests PRIVATE
  RIG_PROCEDURES_DIR="${PROJECT_SOURCE_DIR}/procedures/examples")
add_dependencies(web_tests rig)
