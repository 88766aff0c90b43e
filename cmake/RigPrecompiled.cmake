# Precompiled headers (RIG_PCH, on by default): Eigen, nlohmann-json, CLI11 and GoogleTest are
# parsed once per target instead of once per file, which was most of each file's ~15 s
# (docs/benchmarks.md has the figures). Only headers nearly every file of the target includes
# are listed: a precompiled header a file does not need still costs it the load.
option(RIG_PCH "Precompile the heavy third-party headers" ON)

set(RIG_PCH_BASE <Eigen/Core> <Eigen/Geometry> <filesystem> <map> <optional> <string> <vector>)

# rig_precompile(target [header ...]): the base set plus the given headers.
function(rig_precompile target)
  if(RIG_PCH)
    target_precompile_headers(${target} PRIVATE ${RIG_PCH_BASE} ${ARGN})
  endif()
endfunction()
