# Unit tests of rig::plot: geometry against values worked out by hand, and the SVG text.
rig_test(plot_tests
  SOURCES svg_test.cpp axis_test.cpp bar_chart_test.cpp scatter_test.cpp timeline_test.cpp
          sphere_map_test.cpp density_test.cpp
  LIBS rig::plot
  UNITY_ALONE timeline_test.cpp)  # its chart() is scatter_test.cpp's name too
