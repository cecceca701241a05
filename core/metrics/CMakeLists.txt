add_library(cuvtrack_metrics
  assignment.cpp
  collisions.cpp
  coverage.cpp
  ospa.cpp
)
target_include_directories(cuvtrack_metrics PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(cuvtrack_metrics PUBLIC cuvtrack_geometry Eigen3::Eigen PRIVATE cuvtrack_warnings)

cuvtrack_add_test(metrics_test unit
  test/assignment_test.cpp
  test/collisions_test.cpp
  test/coverage_test.cpp
  test/ospa_test.cpp
)
target_link_libraries(metrics_test PRIVATE cuvtrack_metrics)

cuvtrack_add_test(metrics_property_test property
  test/ospa_property_test.cpp
)
target_link_libraries(metrics_property_test PRIVATE cuvtrack_metrics rapidcheck)

if(CUVTRACK_BENCHMARKS)
  add_executable(metrics_bench bench/collisions_bench.cpp)
  target_link_libraries(metrics_bench PRIVATE cuvtrack_metrics benchmark::benchmark cuvtrack_warnings)
endif()
