# -DRIG_SANITIZE=ON: every target with ASan and UBSan, UB fatal (scripts/sanitize, CI).
# -DRIG_FUZZ=ON: every target with libFuzzer's coverage instrumentation, so that the harnesses
# of tests/fuzz see into the libraries they call. Both are set before any target exists.
if(RIG_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(RIG_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "RIG_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
