# The whole robot as one agent: beacons, cells, exchange sets, the PHD protocol and control.
add_library(cuvtrack_robot robot_agent.cpp)
target_include_directories(cuvtrack_robot PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(cuvtrack_robot PUBLIC cuvtrack_phd_agent cuvtrack_control cuvtrack_geometry PRIVATE cuvtrack_warnings)

cuvtrack_add_test(robot_agent_test unit test/robot_agent_test.cpp)
target_link_libraries(robot_agent_test PRIVATE cuvtrack_robot cuvtrack_network)
