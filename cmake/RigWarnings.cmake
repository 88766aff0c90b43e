# rig_target_warnings(target): the warning set every rig target is built with.
# -Wnull-dereference is left out: GCC 12 reports false positives inside libstdc++ at -O2.
# CI configures with -DRIG_WERROR=ON so that a new warning fails the run.
function(rig_target_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow
                         -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
                         -Woverloaded-virtual -Wimplicit-fallthrough)
  if(RIG_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
