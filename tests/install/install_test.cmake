# cmake -DBUILD_DIR=... -DSOURCE_DIR=... -P install_test.cmake
# Installs into a temporary prefix outside both trees, moves the prefix (so that no path fixed
# at install time resolves), and runs `rig demo` from there with the source and build trees out
# of reach:
# - where user namespaces work (unshare --user --map-root-user --mount, or unshare --mount as
#   root), in a private mount namespace with an empty read-only tmpfs over each tree, so that
#   the binary's compiled-in fallbacks (RIG_SOURCE_DEFAULT_PROFILE, RIG_SOURCE_PROCEDURES_DIR)
#   and build/share/rig do not exist for it;
# - else under `strace -f -e trace=%file`, failing when any file system call names a path
#   inside either tree.
# Either way the demo must also say that it used the prefix's profile and procedure.

# A work directory outside both trees (else hiding the trees would hide the prefix too).
set(WORK_DIR_NAME rig-install-test)
include(${CMAKE_CURRENT_LIST_DIR}/work_dir.cmake)
file(REAL_PATH "${SOURCE_DIR}" SOURCE_DIR)
file(REAL_PATH "${BUILD_DIR}" BUILD_DIR)

foreach(tree ${SOURCE_DIR} ${BUILD_DIR})
  cmake_path(IS_PREFIX tree "${WORK_DIR}" NORMALIZE inside)
  if(inside)
    fail("the temporary directory ${WORK_DIR} is inside ${tree}: set TMPDIR elsewhere")
  endif()
endforeach()

execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/installed
                RESULT_VARIABLE status OUTPUT_QUIET)
if(NOT status EQUAL 0)
  fail("cmake --install failed: ${status}")
endif()
file(RENAME ${WORK_DIR}/installed ${WORK_DIR}/moved)
set(prefix ${WORK_DIR}/moved)
foreach(file bin/rig share/rig/default.toml share/rig/command-word.toml share/rig/plc-coils.toml
             share/rig/procedures/paper.toml share/rig/procedures/quick6.toml
             share/rig/procedures/sphere24.toml share/rig/procedures/attitude24.toml
             share/rig/procedures/plane-scan.toml share/rig/examples/paper-table1.csv
             share/man/man1/rig.1.gz share/bash-completion/completions/rig)
  if(NOT EXISTS ${prefix}/${file})
    fail("not installed: ${file}")
  endif()
endforeach()

# The trees to hide, the deeper first (the build tree is usually inside the source tree: once
# the source is covered, the build tree under it no longer exists to be covered).
string(LENGTH "${SOURCE_DIR}" source_length)
string(LENGTH "${BUILD_DIR}" build_length)
if(build_length GREATER source_length)
  set(trees ${BUILD_DIR} ${SOURCE_DIR})
else()
  set(trees ${SOURCE_DIR} ${BUILD_DIR})
endif()
# In the new mount namespace: an empty read-only tmpfs over each tree, checked to be empty,
# then the command. Exit 97: the trees could not be hidden (no demo was run). No semicolons:
# the script is an element of a CMake list.
set(hide [=[
for tree in "$@"
do
  [ "$tree" = -- ] && break
  mount -t tmpfs -o ro,size=4k rig-out-of-reach "$tree" 2>/dev/null || exit 97
done
for tree in "$@"
do
  shift
  [ "$tree" = -- ] && break
  [ -z "$(ls -A "$tree" 2>/dev/null)" ] || exit 97  # a tree inside one hidden is gone: fine
done
exec "$@"
]=])

set(isolation "")
foreach(unshare_flags "--user;--map-root-user;--mount" "--mount")
  execute_process(COMMAND unshare ${unshare_flags} sh -c "${hide}" hide ${trees} -- true
                  RESULT_VARIABLE status OUTPUT_QUIET ERROR_QUIET)
  if(status EQUAL 0)
    set(isolation unshare ${unshare_flags} sh -c "${hide}" hide ${trees} --)
    string(REPLACE ";" " " how "unshare ${unshare_flags}, tmpfs over ${trees}")
    break()
  endif()
endforeach()

set(trace ${WORK_DIR}/file-calls.txt)
if(NOT isolation)
  find_program(STRACE strace)  # scripts/test installs it
  if(NOT STRACE)
    fail("neither can this user make a mount namespace (unshare) nor is strace installed: "
         "cannot put the source and build trees out of reach of the installed rig")
  endif()
  execute_process(COMMAND ${STRACE} -f -qq -o ${WORK_DIR}/probe.txt true
                  RESULT_VARIABLE status OUTPUT_QUIET ERROR_VARIABLE err)
  if(NOT status EQUAL 0)
    fail("neither unshare nor strace works here (strace: ${err})")
  endif()
  # -s: whole paths, not strace's first 32 characters.
  set(isolation ${STRACE} -f -qq -s 4096 -e trace=%file -o ${trace})
  set(how "strace -e trace=%file")
  message(STATUS "no mount namespace here: tracing the installed rig's file calls instead")
endif()

execute_process(COMMAND ${isolation} ${prefix}/bin/rig demo --speed 50
                WORKING_DIRECTORY ${WORK_DIR}
                RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status EQUAL 0)
  fail("rig demo from the prefix (${how}) exited ${status}:\n${err}")
endif()
# With strace: no file call of the last command named a path inside either tree.
macro(check_trace)
  if(EXISTS ${trace})
    # The trees as regular expressions: a path may hold + . ( and the like.
    string(REGEX REPLACE "([][+.*?()^$|\\])" "\\\\\\1" source_re "${SOURCE_DIR}")
    string(REGEX REPLACE "([][+.*?()^$|\\])" "\\\\\\1" build_re "${BUILD_DIR}")
    file(STRINGS ${trace} reaching REGEX "\"(${source_re}|${build_re})(/|\")")
    if(reaching)
      string(REPLACE ";" "\n" reaching "${reaching}")
      fail("the installed rig reached into the source or build tree:\n${reaching}")
    endif()
  endif()
endmacro()
check_trace()
string(FIND "${err}" "procedure ${prefix}/share/rig/procedures/paper.toml" procedure_at)
string(FIND "${err}" "profile ${prefix}/share/rig/default.toml" profile_at)
# The binary's compiled-in fallbacks are the source tree's files: none may show.
string(FIND "${out}${err}" "${SOURCE_DIR}/" source_at)
string(FIND "${out}${err}" "${BUILD_DIR}/" build_at)
if(procedure_at EQUAL -1 OR profile_at EQUAL -1 OR NOT source_at EQUAL -1 OR
   NOT build_at EQUAL -1)
  fail("the installed rig did not use its own files:\n${err}")
endif()
string(FIND "${out}" "Model affine" report_at)
if(report_at EQUAL -1)
  fail("no report from the installed demo:\n${out}")
endif()
if(EXISTS ${WORK_DIR}/rig.db)
  fail("rig demo without --db left ./rig.db")
endif()
# The shipped files by name, from the prefix alone: a procedure and a profile, and a name that
# matches nothing listing what is shipped.
execute_process(COMMAND ${isolation} ${prefix}/bin/rig --rig command-word validate quick6
                WORKING_DIRECTORY ${WORK_DIR}
                RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
check_trace()
string(FIND "${out}" "procedure quick6 (${prefix}/share/rig/procedures/quick6.toml)" named_at)
if(NOT status EQUAL 0 OR named_at EQUAL -1)
  fail("rig --rig command-word validate quick6 from the prefix exited ${status}:\n${out}${err}")
endif()
execute_process(COMMAND ${isolation} ${prefix}/bin/rig validate quick7
                WORKING_DIRECTORY ${WORK_DIR}
                RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
check_trace()
string(CONCAT listed "rig: procedure 'quick7': no such file here, and rig ships none of that "
       "name (shipped: attitude24, paper, plane-scan, quick6, sphere24 in "
       "${prefix}/share/rig/procedures)")
string(FIND "${err}" "${listed}" listed_at)
if(NOT status EQUAL 2 OR listed_at EQUAL -1)
  fail("rig validate quick7 from the prefix exited ${status}:\n${err}")
endif()

message(STATUS "rig demo ran from the moved prefix, source and build trees out of reach "
               "(${how})")
file(REMOVE_RECURSE ${WORK_DIR})
