# Compile time per file (docs/benchmarks.md, "Build" has the figures and the commands).
#
# RIG_FULL_DEBUG_INFO (off): RelWithDebInfo builds with -g1 (functions and line tables: enough
# for backtraces and profilers) instead of -g. Full debug info was half of each file's compile
# time: the time goes into optimising and describing the template instances of Eigen,
# nlohmann-json and CLI11, not into parsing them.
option(RIG_FULL_DEBUG_INFO "RelWithDebInfo with full -g debug information" OFF)
if(NOT RIG_FULL_DEBUG_INFO)
  add_compile_options($<$<CONFIG:RelWithDebInfo>:-g1>)
endif()

# Precompiled headers (the former RIG_PCH) are gone: they saved nothing measurable per file
# (parsing is not where the time goes), and with one unity batch per target every header is
# parsed once per target anyway.

# RIG_UNITY_BUILD (on): each library and test executable compiled as one unity batch (one
# generated .cpp including its files), so that the template instances its files share
# (nlohmann-json, CLI11, Eigen, GoogleTest) are optimised and emitted once per target instead of
# once per file (docs/benchmarks.md, "Build", has the figures). Also clean with clang,
# the sanitizers and the fuzzers (scripts/sanitize).
option(RIG_UNITY_BUILD "Compile each target's sources in unity batches" ON)

# rig_unity(target batch_size [ALONE file ...]): a unity build of `target`, `batch_size` files
# a batch; the ALONE files (paths relative to the target's folder) compiled on their own, for
# file-local names that would collide with another file's in one batch.
function(rig_unity target batch_size)
  cmake_parse_arguments(ARG "" "" "ALONE" ${ARGN})
  if(NOT RIG_UNITY_BUILD)
    return()
  endif()
  set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${batch_size})
  get_target_property(folder ${target} SOURCE_DIR)
  foreach(file ${ARG_ALONE})
    set_source_files_properties(${folder}/${file} TARGET_DIRECTORY ${target}
                                PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
  endforeach()
  # GCC's -Wsubobject-linkage takes a source file included into a batch for a header: a class
  # there with a member of a file-local type is no ODR risk in a unity build.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE -Wno-subobject-linkage)
  endif()
endfunction()

# RIG_FRONT_END_OPTIMIZATION (-O1): one flag, the optimisation of the code whose speed nobody
# waits for (rig::app, its charts in rig::plot and the command line: arguments, reports,
# figures, file formats; the tests' own code) in place of the build type's -O2. The libraries
# they call (solver, drivers, db, procedures) keep -O2. Empty: the build type's level
# everywhere.
set(RIG_FRONT_END_OPTIMIZATION "-O1" CACHE STRING
    "Optimisation of rig::app, rig::plot, the command line, the tests (empty: build type's)")

# rig_front_end(target ...): those targets at RIG_FRONT_END_OPTIMIZATION in RelWithDebInfo and
# Release.
function(rig_front_end)
  if(RIG_FRONT_END_OPTIMIZATION)
    foreach(target ${ARGN})
      target_compile_options(${target} PRIVATE
        "$<$<CONFIG:RelWithDebInfo,Release>:${RIG_FRONT_END_OPTIMIZATION}>")
    endforeach()
  endif()
endfunction()
