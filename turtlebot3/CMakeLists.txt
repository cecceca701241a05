# The TurtleBot3 side: ROS-free mapping libraries (always built and unit tested) and, when
# pkg-config finds Debian's ROS 1 (CUVTRACK_ROS), the nodes and the rosmaster integration test.

# The robot side: sensing and the pure topic <-> agent maps (no ROS types), on core and the
# onboard formats only. cuvtrack_node links nothing else.
add_library(cuvtrack_tb3 STATIC
  agent_port.cpp
  epoch_log.cpp
  flight_recorder.cpp
  marker_detection.cpp
  robot_bridge.cpp
  robot_setup.cpp
  ros_mapping.cpp
  scan_render.cpp
)
target_include_directories(cuvtrack_tb3 PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cuvtrack_tb3 PUBLIC cuvtrack_robot cuvtrack_onboard PRIVATE cuvtrack_warnings)

# What the robot's computer runs (cross-built and run under qemu by the aarch64 preset too).
cuvtrack_add_test(tb3_robot_test unit
  test/marker_detection_test.cpp
  test/ros_mapping_test.cpp
  test/epoch_log_test.cpp
  test/robot_bridge_test.cpp
  test/flight_recorder_robot_test.cpp
)
target_link_libraries(tb3_robot_test PRIVATE cuvtrack_tb3)
target_compile_definitions(tb3_robot_test PRIVATE CUVTRACK_TB3_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/test/data")
if(CUVTRACK_CORE_ONLY)
  return()
endif()

# The simulator's side and the protocol node's agents: these link the harness.
add_library(cuvtrack_tb3_sim STATIC
  protocol_bridge.cpp
  sim_bridge.cpp
  team_setup.cpp
)
target_link_libraries(cuvtrack_tb3_sim PUBLIC cuvtrack_tb3 cuvtrack_sim cuvtrack_network PRIVATE cuvtrack_warnings)

cuvtrack_add_test(tb3_test unit
  test/agent_port_test.cpp
  test/flight_recorder_test.cpp
  test/setup_test.cpp
)
target_link_libraries(tb3_test PRIVATE cuvtrack_tb3 cuvtrack_tb3_sim cuvtrack_cli)
target_compile_definitions(tb3_test PRIVATE CUVTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CUVTRACK_TB3_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/test/data")

if(NOT CUVTRACK_ROS_FOUND)
  return()
endif()

# The ROS 1 message libraries are header-only; roscpp brings the transport.
add_library(cuvtrack_ros_deps INTERFACE)
target_link_libraries(cuvtrack_ros_deps INTERFACE PkgConfig::ROSCPP PkgConfig::ROS_MSGS)
# ROS 1 headers are not -Wpedantic clean: include them as system headers.
get_target_property(_ros_includes PkgConfig::ROSCPP INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(cuvtrack_ros_deps SYSTEM INTERFACE ${_ros_includes})

# ROS 1's generated messages use std::allocator<void>::rebind (gone in C++20): the two ROS
# translation units are C++17 and see the agent only through robot_bridge.h / sim_bridge.h.
add_executable(cuvtrack_node robot_node.cpp)
target_link_libraries(cuvtrack_node PRIVATE cuvtrack_tb3 cuvtrack_ros_deps cuvtrack_warnings)
add_executable(cuvtrack_protocol_node robot_node.cpp)
target_compile_definitions(cuvtrack_protocol_node PRIVATE CUVTRACK_PROTOCOL_NODE)
target_link_libraries(cuvtrack_protocol_node PRIVATE cuvtrack_tb3_sim cuvtrack_ros_deps cuvtrack_warnings)
add_executable(cuvtrack_sim_node sim_node.cpp)
target_link_libraries(cuvtrack_sim_node PRIVATE cuvtrack_tb3_sim cuvtrack_ros_deps cuvtrack_warnings)
set_target_properties(cuvtrack_node cuvtrack_protocol_node cuvtrack_sim_node PROPERTIES CXX_STANDARD 17)

add_executable(cuvtrack_ros_check ros_check.cpp)
target_link_libraries(cuvtrack_ros_check PRIVATE cuvtrack_tb3_sim cuvtrack_warnings)

# roslaunch finds nodes by package: the build directory is the package "cuvtrack"
# (ROS_PACKAGE_PATH=<build>/turtlebot3, see turtlebot3/README.md).
configure_file(package.xml ${CMAKE_CURRENT_BINARY_DIR}/package.xml COPYONLY)
configure_file(launch/demo.launch ${CMAKE_CURRENT_BINARY_DIR}/launch/demo.launch COPYONLY)
configure_file(launch/robot.launch ${CMAKE_CURRENT_BINARY_DIR}/launch/robot.launch COPYONLY)

add_test(NAME ros_rosmaster_test
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test/rosmaster_test.py
          --bin ${CMAKE_CURRENT_BINARY_DIR}
          --scenario ${PROJECT_SOURCE_DIR}/scenarios/hardware_4x4.json
          --cuv $<TARGET_FILE:cuv>
          --deadlock-scenario ${PROJECT_SOURCE_DIR}/scenarios/deadlock_sequential_paper.json
          --duration 60)
set_tests_properties(ros_rosmaster_test PROPERTIES LABELS ros TIMEOUT 400 RUN_SERIAL ON)
