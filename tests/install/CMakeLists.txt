# rig installed into a temporary prefix, the prefix moved elsewhere, and `rig demo` run from
# there: it must find its profile and procedures relative to itself, not in this source tree.
add_test(NAME Install.DemoRunsFromAMovedPrefix
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}
                 -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
set_tests_properties(Install.DemoRunsFromAMovedPrefix PROPERTIES TIMEOUT 300)
