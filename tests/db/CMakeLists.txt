# tests for db: the store, its schema and migrations, the CSV importer, fit JSON.
rig_test(db_tests
  SOURCES database_test.cpp store_test.cpp csv_import_test.cpp fit_json_test.cpp lease_test.cpp
          fit_status_test.cpp store_scale_test.cpp reading_blocks_test.cpp store_admin_test.cpp
          pg_sql_test.cpp packed_fields_test.cpp store_batches_test.cpp reference_samples_test.cpp
          set_aside_blocks_test.cpp labels_test.cpp step_chamber_test.cpp
  LIBS rig::db SQLite::SQLite3)
# pg_sql_test.cpp reads db/'s private connection header.
target_include_directories(db_tests PRIVATE ${PROJECT_SOURCE_DIR}/db/src)
