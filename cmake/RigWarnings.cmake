# rig_target_warnings(target): the warning set every rig target is built with.
# CI configures with -DRIG_WERROR=ON so that a new warning fails the run.
function(rig_target_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow
                         -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
                         -Woverloaded-virtual -Wnull-dereference -Wimplicit-fallthrough)
  if(RIG_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
