# libFuzzer harnesses (-DRIG_FUZZ=ON, clang only): the CSV import, the TOML parsers (procedures,
# profiles, truth files), the register codec and the central store's packed reading blocks.
# Each crash found becomes a regression test in the ordinary suite. CI runs each for a short
# fixed time (scripts/fuzz).
foreach(target csv procedure profile codec blocks)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  rig_target_warnings(fuzz_${target})
endforeach()
target_link_libraries(fuzz_csv PRIVATE rig::db)
target_link_libraries(fuzz_procedure PRIVATE rig::procedures)
target_link_libraries(fuzz_profile PRIVATE rig::drivers)
target_link_libraries(fuzz_codec PRIVATE rig::drivers)
target_link_libraries(fuzz_blocks PRIVATE rig::db)
target_include_directories(fuzz_blocks PRIVATE ${PROJECT_SOURCE_DIR}/db/src)  # db/'s private header
