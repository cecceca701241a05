add_library(cuvtrack_agent
  agent.cpp
  exchange_set.cpp
  exchange_set_agent.cpp
  exchange_walk.cpp
  naive_blocking_agent.cpp
  sequential_exchange_agent.cpp
)
target_include_directories(cuvtrack_agent PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(cuvtrack_agent PUBLIC cuvtrack_messages cuvtrack_geometry PRIVATE cuvtrack_warnings)

cuvtrack_add_test(agent_test unit
  test/agent_test_util.cpp
  test/exchange_set_test.cpp
  test/exchange_set_agent_test.cpp
  test/exchange_walk_test.cpp
  test/naive_blocking_agent_test.cpp
  test/sequential_exchange_agent_test.cpp
)
target_link_libraries(agent_test PRIVATE cuvtrack_agent)

# The distributed PHD filter (issue 4): its own library so the exchange protocols do not
# depend on core/phd.
add_library(cuvtrack_phd_agent
  phd_agent.cpp
  phd_payload.cpp
  phd_regions.cpp
  row_spans.cpp
)
target_include_directories(cuvtrack_phd_agent PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(cuvtrack_phd_agent PUBLIC cuvtrack_agent cuvtrack_phd PRIVATE cuvtrack_warnings)

cuvtrack_add_test(phd_agent_test unit test/phd_agent_test.cpp test/agent_test_util.cpp)
# The tests drive the agents with centrally computed plans (core/oracle).
target_link_libraries(phd_agent_test PRIVATE cuvtrack_phd_agent cuvtrack_oracle)
