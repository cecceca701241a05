# Figures of the evaluation (trajectories, snapshots, box plots) and the cairo canvas that
# `cuv cells --svg` draws on too.
pkg_check_modules(FONTCONFIG REQUIRED IMPORTED_TARGET fontconfig)

add_library(cuvtrack_plot STATIC
  box_plot.cpp
  canvas.cpp
  figure.cpp
  image.cpp
  marks.cpp
  snapshot_plot.cpp
  trajectory_plot.cpp
)
target_include_directories(cuvtrack_plot PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(cuvtrack_plot
  PUBLIC cuvtrack_geometry cuvtrack_io
  PRIVATE PkgConfig::CAIRO PkgConfig::FONTCONFIG cuvtrack_warnings)

cuvtrack_add_test(plot_test unit
  test/box_plot_test.cpp
  test/canvas_test.cpp
  test/image_test.cpp
  test/snapshot_plot_test.cpp
  test/trajectory_plot_test.cpp
)
target_link_libraries(plot_test PRIVATE cuvtrack_plot PkgConfig::CAIRO)
