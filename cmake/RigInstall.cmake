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

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME rig)
set(CPACK_PACKAGE_CONTACT "rig maintainers <rig@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Calibrates three-axis magnetometers on a Modbus three-axis turntable")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
include(CPack)
