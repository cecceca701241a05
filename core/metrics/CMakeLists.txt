add_library(cuvtrack_metrics
  assignment.cpp
  ospa.cpp
)
target_include_directories(cuvtrack_metrics PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cuvtrack_metrics PUBLIC Eigen3::Eigen PRIVATE cuvtrack_warnings)

cuvtrack_add_test(metrics_test unit
  test/assignment_test.cpp
  test/ospa_test.cpp
)
target_link_libraries(metrics_test PRIVATE cuvtrack_metrics)

cuvtrack_add_test(metrics_property_test property
  test/ospa_property_test.cpp
)
target_link_libraries(metrics_property_test PRIVATE cuvtrack_metrics rapidcheck)
