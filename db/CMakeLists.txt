# rig::db: the store, an SQLite file on each rig or the lab's central PostgreSQL (libpqxx).
# Every SQL string of the project is in this folder.
add_library(rig_db
  src/database.cpp
  src/migrations.cpp
  src/central_schema.cpp
  src/pg_connection.cpp
  src/push.cpp
  src/push_content.cpp
  src/push_verify.cpp
  src/store.cpp
  src/store_sessions.cpp
  src/store_steps.cpp
  src/store_temperatures.cpp
  src/store_fits.cpp
  src/store_events.cpp
  src/store_batches.cpp
  src/store_reference.cpp
  src/store_set_aside.cpp
  src/store_fit_summaries.cpp
  src/store_leases.cpp
  src/store_readings.cpp
  src/store_columns.cpp
  src/reading_blocks.cpp
  src/packed_fields.cpp
  src/labels.cpp
  src/label_rule.cpp
  src/store_admin.cpp
  src/fit_json.cpp
  src/csv_import.cpp
  src/csv_lines.cpp
  src/sha256.cpp
  src/utf8.cpp
)
add_library(rig::db ALIAS rig_db)
# libpqxx's headers stay in the one file that talks to the server.
set_source_files_properties(src/pg_connection.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_include_directories(rig_db PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(rig_db PUBLIC rig::solver nlohmann_json::nlohmann_json
                             PRIVATE SQLite::SQLite3 OpenSSL::Crypto PkgConfig::PQXX Threads::Threads)
rig_target_warnings(rig_db)
