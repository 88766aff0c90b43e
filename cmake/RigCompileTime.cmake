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

# RIG_PCH (off): precompiled headers for Eigen, nlohmann-json, CLI11 and GoogleTest, once per
# target. Measured: no gain on these files (parsing is not where their time goes), and GCC 12
# then reports a false -Warray-bounds inside libstdc++ (rig/app/session_fit.cpp), which
# -DRIG_WERROR=ON turns into a failed build. Kept as an option for other compilers.
option(RIG_PCH "Precompile the heavy third-party headers" OFF)

set(RIG_PCH_BASE <Eigen/Core> <Eigen/Geometry> <filesystem> <map> <optional> <string> <vector>)

# rig_precompile(target [header ...]): the base set plus the given headers.
function(rig_precompile target)
  if(RIG_PCH)
    target_precompile_headers(${target} PRIVATE ${RIG_PCH_BASE} ${ARGN})
  endif()
endfunction()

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
# waits for (rig::app and the command line: arguments, reports, file formats; the tests' own
# code) in place of the build type's -O2. The libraries they call (solver, drivers, db,
# procedures) keep -O2. Empty: the build type's level everywhere.
set(RIG_FRONT_END_OPTIMIZATION "-O1" CACHE STRING
    "Optimisation of rig::app, the command line and the tests (empty: the build type's)")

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
