# rig::app: the application, by capability, one folder each (its CMakeLists says what it is for
# and what it may use), with the public headers in the same grouping under
# rig/include/rig/app/. Prints nothing and never exits: the front ends (rig/cli, rig/web) do.
add_library(rig_app STATIC)
add_subdirectory(common)
add_subdirectory(fit)
add_subdirectory(run)
add_subdirectory(review)
add_subdirectory(export)
add_subdirectory(central)
add_subdirectory(design)

add_library(rig::app ALIAS rig_app)
target_include_directories(rig_app PUBLIC ${PROJECT_SOURCE_DIR}/rig/include
                                   PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rig_app
  PUBLIC rig::db rig::solver rig::drivers rig::procedures nlohmann_json::nlohmann_json
  PRIVATE tomlplusplus::tomlplusplus rig::plot OpenSSL::Crypto)
target_compile_definitions(rig_app PRIVATE
  RIG_SOURCE_PROCEDURES_DIR="${PROJECT_SOURCE_DIR}/procedures/examples"
  RIG_SOURCE_PROFILES_DIR="${PROJECT_SOURCE_DIR}/drivers/profiles")
rig_target_warnings(rig_app)
