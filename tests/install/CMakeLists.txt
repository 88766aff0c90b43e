# rig installed into a temporary prefix, the prefix moved elsewhere, and `rig demo` run from
# there with the source and build trees out of its reach (a mount namespace with the trees
# covered, or else strace watching its file calls): it must find its profile and procedures
# relative to itself.
add_test(NAME Install.DemoRunsFromAMovedPrefix
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}
                 -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
set_tests_properties(Install.DemoRunsFromAMovedPrefix PROPERTIES TIMEOUT 300)
# The .deb, made by cpack from the built tree, passes lintian without errors (issue 26).
add_test(NAME Install.DebPassesLintian
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/deb_test.cmake)
set_tests_properties(Install.DebPassesLintian PROPERTIES TIMEOUT 600)
