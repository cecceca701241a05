add_library(cuvtrack_control
  coverage_control.cpp
  robot_decision.cpp
)
target_include_directories(cuvtrack_control PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(cuvtrack_control PUBLIC cuvtrack_geometry PRIVATE cuvtrack_warnings)

cuvtrack_add_test(control_test unit
  test/coverage_control_test.cpp
)
target_link_libraries(control_test PRIVATE cuvtrack_control)
