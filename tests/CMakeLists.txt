# One folder of tests per library; each adds its executables with rig_test().
add_subdirectory(support)
add_subdirectory(solver)
add_subdirectory(drivers)
add_subdirectory(procedures)
add_subdirectory(db)
add_subdirectory(cli)
add_subdirectory(engine)
