# PHD properties (ctest label `property`): the distributed PHD filter against the centralized
# oracle under lockstep, random, PCT and exhaustive schedules, and the paper's slips as
# regression counterexamples. RC_PARAMS is honoured (testing/rapidcheck_defaults.cpp).
cuvtrack_add_test(phd_properties property
  phd_properties_test.cpp
  phd_paper_slips_test.cpp
  phd_scenario_test.cpp
  phd_generators.cpp
)
cuvtrack_rapidcheck_defaults(phd_properties 300 100)
target_link_libraries(phd_properties PRIVATE cuvtrack_property_support cuvtrack_network rapidcheck rapidcheck_gtest)
target_compile_definitions(phd_properties PRIVATE CUV_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios")

# Message cost (messages and bytes per robot per epoch, 10 … 100 robots) and the step benchmark.
add_executable(phd_message_cost bench/phd_message_cost.cpp)
target_link_libraries(phd_message_cost PRIVATE cuvtrack_network cuvtrack_warnings)
if(CUVTRACK_BENCHMARKS)
  add_executable(phd_agent_bench bench/phd_agent_bench.cpp)
  target_link_libraries(phd_agent_bench PRIVATE cuvtrack_network benchmark::benchmark cuvtrack_warnings)
endif()
