# rig::db: the SQLite store. Every SQL string of the project is in this folder.
add_library(rig_db
  src/database.cpp
  src/migrations.cpp
  src/store.cpp
  src/store_leases.cpp
  src/store_readings.cpp
  src/reading_blocks.cpp
  src/labels.cpp
  src/store_admin.cpp
  src/fit_json.cpp
  src/csv_import.cpp
  src/sha256.cpp
  src/utf8.cpp
)
add_library(rig::db ALIAS rig_db)
target_include_directories(rig_db PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(rig_db PUBLIC rig::solver nlohmann_json::nlohmann_json
                             PRIVATE SQLite::SQLite3 OpenSSL::Crypto)
rig_target_warnings(rig_db)
