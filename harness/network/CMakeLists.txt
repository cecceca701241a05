add_library(cuvtrack_network
  commutation.cpp
  deadlock.cpp
  draws.cpp
  explorer.cpp
  faults.cpp
  phd_model.cpp
  protocol_model.cpp
  run.cpp
  scenario.cpp
  strict_json.cpp
  scheduler.cpp
  search_support.cpp
  source_sets.cpp
  trace.cpp
  world.cpp
)
target_include_directories(cuvtrack_network PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(cuvtrack_network
  PUBLIC cuvtrack_io cuvtrack_onboard cuvtrack_agent cuvtrack_phd_agent cuvtrack_oracle nlohmann_json::nlohmann_json
  PRIVATE Boost::headers cuvtrack_warnings)

if(CUVTRACK_CORE_ONLY)
  return()  # the robot-side build needs the library only
endif()

cuvtrack_add_test(network_test unit
  test/deadlock_test.cpp
  test/draws_test.cpp
  test/explorer_test.cpp
  test/faults_test.cpp
  test/paper_counterexamples_test.cpp
  test/scenario_test.cpp
  test/scheduler_test.cpp
  test/source_sets_test.cpp
  test/trace_test.cpp
  test/world_test.cpp
)
target_link_libraries(network_test PRIVATE cuvtrack_network)
target_compile_definitions(network_test PRIVATE CUV_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios")

if(CUVTRACK_BENCHMARKS)
  add_executable(explore_bench bench/explore_bench.cpp)
  target_link_libraries(explore_bench PRIVATE cuvtrack_network benchmark::benchmark cuvtrack_warnings)
endif()
