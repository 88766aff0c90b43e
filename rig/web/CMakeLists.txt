# rig::web, the web front end (`rig serve`): HTTP routes and pages over rig::app, nothing more.
# cpp-httplib is Debian's libcpp-httplib-dev (a compiled library with its header); its
# pkg-config file gives the defines its header must be compiled with to match the library.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)
add_library(rig_web STATIC
  server.cpp
  connections.cpp
  heavy.cpp
  page.cpp
  api.cpp
  pages.cpp
  edit.cpp
  review_actions.cpp
  compare.cpp
  batch_page.cpp
  live.cpp
)
add_library(rig::web ALIAS rig_web)
target_include_directories(rig_web PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                   PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rig_web PUBLIC rig::app PRIVATE PkgConfig::HTTPLIB Threads::Threads)
rig_target_warnings(rig_web)
