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
