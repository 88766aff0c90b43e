# rig::app, the application (rig/app, public headers in rig/include/rig/app), and over it its
# front ends: rig::web (rig/web, `rig serve`) and the `rig` executable (rig/cli), which only
# parse, call rig::app and render.
add_subdirectory(app)
add_subdirectory(web)
add_subdirectory(cli)
