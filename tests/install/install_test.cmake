# cmake -P install_test.cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=...
# Installs, moves the prefix (so that no path fixed at install time resolves), runs the demo.
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/installed
                RESULT_VARIABLE status OUTPUT_QUIET)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "cmake --install failed: ${status}")
endif()
file(RENAME ${WORK_DIR}/installed ${WORK_DIR}/moved)
set(prefix ${WORK_DIR}/moved)
foreach(file bin/rig share/rig/default.toml share/rig/procedures/paper.toml share/man/man1/rig.1
             share/bash-completion/completions/rig)
  if(NOT EXISTS ${prefix}/${file})
    message(FATAL_ERROR "not installed: ${file}")
  endif()
endforeach()

execute_process(COMMAND ${prefix}/bin/rig demo --speed 50
                WORKING_DIRECTORY ${WORK_DIR}
                RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "rig demo from the prefix exited ${status}:\n${err}")
endif()
string(FIND "${err}" "procedure ${prefix}/share/rig/procedures/paper.toml" procedure_at)
string(FIND "${err}" "profile ${prefix}/share/rig/default.toml" profile_at)
# The binary's compiled-in fallbacks are the source tree's files: none may show.
string(FIND "${out}${err}" "${SOURCE_DIR}/procedures/" source_procedure_at)
string(FIND "${out}${err}" "${SOURCE_DIR}/drivers/" source_profile_at)
if(procedure_at EQUAL -1 OR profile_at EQUAL -1 OR NOT source_procedure_at EQUAL -1 OR
   NOT source_profile_at EQUAL -1)
  message(FATAL_ERROR "the installed rig did not use its own files:\n${err}")
endif()
string(FIND "${out}" "Model affine" report_at)
if(report_at EQUAL -1)
  message(FATAL_ERROR "no report from the installed demo:\n${out}")
endif()
if(EXISTS ${WORK_DIR}/rig.db)
  message(FATAL_ERROR "rig demo without --db left ./rig.db")
endif()
file(REMOVE_RECURSE ${WORK_DIR})
