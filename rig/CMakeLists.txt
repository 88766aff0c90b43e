# rig::app, the application (rig/app, public headers in rig/include/rig/app), and under it the
# `rig` executable (rig/cli), which only parses, calls rig::app and prints.
add_subdirectory(app)
add_subdirectory(cli)
