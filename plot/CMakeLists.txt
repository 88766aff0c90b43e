# rig::plot: chart geometry and SVG text (axes with nice ticks, bar charts, scatter plots, a
# timeline, an equal-area map of the sphere). Pure: no I/O, no dependency on the other folders,
# so that any renderer (the HTML report, later rig/web) draws the same figures.
add_library(rig_plot
  src/svg.cpp
  src/axis.cpp
  src/chart_frame.cpp
  src/bar_chart.cpp
  src/scatter.cpp
  src/timeline.cpp
  src/line_chart.cpp
  src/sphere_map.cpp
  src/density.cpp
)
add_library(rig::plot ALIAS rig_plot)
target_include_directories(rig_plot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
rig_target_warnings(rig_plot)
