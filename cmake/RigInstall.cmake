# `cmake --install` and CPack: the command, what it finds relative to itself
# (<prefix>/share/rig: the default profile and the example procedures; see
# drivers/src/profile.cpp and rig/app/common/shipped_files.cpp), the man page and bash completion.
include(GNUInstallDirs)

install(TARGETS rig RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# Every shipped profile and example procedure, found by name (`--rig command-word`,
# `rig validate quick6`; rig/app/common/shipped_files.h), and the example CSVs.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/drivers/profiles/ DESTINATION share/rig
        FILES_MATCHING PATTERN "*.toml")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/procedures/examples/ DESTINATION share/rig/procedures
        FILES_MATCHING PATTERN "*.toml")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples/ DESTINATION share/rig/examples
        FILES_MATCHING PATTERN "*.csv")
# Generated at build time by rig itself (rig/cli/CMakeLists.txt, target rig_help_pages).
install(FILES ${CMAKE_BINARY_DIR}/share/man/man1/rig.1.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES ${CMAKE_BINARY_DIR}/share/bash-completion/completions/rig
        DESTINATION share/bash-completion/completions)

# What Debian policy asks of a package (lintian, tests/install/deb_test.cmake): the copyright
# file in the machine-readable format, a changelog, both under /usr/share/doc/rig, the
# changelog and the man page gzipped with -9n (no timestamp), and a stripped binary.
set(RIG_DEB_DOC ${CMAKE_BINARY_DIR}/share/doc/rig)
configure_file(${PROJECT_SOURCE_DIR}/cmake/deb/changelog.in ${RIG_DEB_DOC}/changelog @ONLY)
add_custom_command(OUTPUT ${RIG_DEB_DOC}/changelog.gz
                   COMMAND gzip -9nkf ${RIG_DEB_DOC}/changelog
                   DEPENDS ${RIG_DEB_DOC}/changelog VERBATIM)
add_custom_target(rig_deb_doc ALL DEPENDS ${RIG_DEB_DOC}/changelog.gz)
install(FILES ${PROJECT_SOURCE_DIR}/cmake/deb/copyright ${RIG_DEB_DOC}/changelog.gz
        DESTINATION ${CMAKE_INSTALL_DOCDIR})

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME rig)
set(CPACK_PACKAGE_CONTACT "rig maintainers <rig-maintainers@example.org>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "calibrates magnetometers on a Modbus three-axis turntable")
# The extended description, below the summary; lines under 80 columns (lintian).
string(CONCAT CPACK_DEBIAN_PACKAGE_DESCRIPTION
    "rig drives a non-magnetic three-axis turntable over Modbus through a\n"
    "scripted sequence of attitudes, samples the magnetometer at each one,\n"
    "keeps every reading in SQLite, fits a compensation model and reports\n"
    "the total-field error before and after compensation.")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
include(CPack)
