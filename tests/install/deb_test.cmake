# cmake -DBUILD_DIR=... -P deb_test.cmake
# Makes the .deb from the built tree (cpack installs what the build made; it compiles nothing)
# and runs lintian on it: no E: line may come back. Also checks what issue 26 found missing:
# the copyright file, the man page gzipped, section science, a stripped binary.
set(WORK_DIR_NAME rig-deb-test)
include(${CMAKE_CURRENT_LIST_DIR}/work_dir.cmake)

find_program(LINTIAN lintian)  # scripts/test installs it
if(NOT LINTIAN)
  fail("lintian is not installed (apt-get install lintian; scripts/test does)")
endif()
execute_process(COMMAND ${CMAKE_CPACK_COMMAND} --config ${BUILD_DIR}/CPackConfig.cmake -B ${WORK_DIR}
                RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
file(GLOB debs ${WORK_DIR}/*.deb)
list(LENGTH debs count)
if(NOT status EQUAL 0 OR NOT count EQUAL 1)
  fail("cpack exited ${status} and made ${count} .deb:\n${out}${err}")
endif()

execute_process(COMMAND dpkg-deb --field ${debs} Section OUTPUT_VARIABLE section
                OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT section STREQUAL "science")
  fail("the .deb's Section is '${section}', not science")
endif()
execute_process(COMMAND dpkg-deb --contents ${debs} OUTPUT_VARIABLE contents)
foreach(file ./usr/bin/rig ./usr/share/doc/rig/copyright ./usr/share/doc/rig/changelog.gz
             ./usr/share/man/man1/rig.1.gz ./usr/share/bash-completion/completions/rig
             ./usr/share/rig/procedures/quick6.toml ./usr/share/rig/examples/paper-table1.csv)
  string(FIND "${contents}" " ${file}\n" at)
  if(at EQUAL -1)
    fail("the .deb lacks ${file}:\n${contents}")
  endif()
endforeach()

# --fail-on none: the E: lines are counted here, and shown whole.
execute_process(COMMAND ${LINTIAN} --fail-on none --no-tag-display-limit ${debs}
                RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status EQUAL 0)
  fail("lintian exited ${status}:\n${out}${err}")
endif()
string(REGEX MATCHALL "(^|\n)E: [^\n]*" errors "${out}")
if(errors)
  string(REPLACE ";" "" errors "${errors}")
  fail("lintian found errors in the .deb:${errors}\n(all it said:\n${out})")
endif()
message(STATUS "lintian: no errors in ${debs}\n${out}")
file(REMOVE_RECURSE ${WORK_DIR})
