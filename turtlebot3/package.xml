<?xml version="1.0"?>
<!-- Lets roslaunch find the nodes in the CMake build directory (no catkin): the build's
     turtlebot3/ directory holds this file and the executables; put it on ROS_PACKAGE_PATH. -->
<package format="2">
  <name>cuvtrack</name>
  <version>0.1.0</version>
  <description>Convex uncertain Voronoi multi-robot multi-target tracking on TurtleBot3 (ROS 1).</description>
  <maintainer email="cuvtrack@example.org">cuvtrack</maintainer>
  <license>MIT</license>
  <depend>roscpp</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>std_msgs</depend>
  <depend>rosgraph_msgs</depend>
</package>
