<!-- One real TurtleBot3 running cuvtrack_node in its namespace, on wall time, with the flight
     recorder on. Bring-up: turtlebot3/README.md ("Real robots").
       roslaunch cuvtrack robot.launch id:=2 config:=/etc/cuvtrack/robot_2.yaml
     The YAML (turtlebot3/config/robot.yaml) names the team file and this robot's id; amcl and
     the Burger's own bring-up (turtlebot3_bringup) publish amcl_pose and scan in the same
     namespace, and the base listens to cmd_vel there. -->
<launch>
  <arg name="id"/>
  <arg name="config"/>
  <param name="use_sim_time" value="false"/>
  <group ns="tb3_$(arg id)">
    <node pkg="cuvtrack" type="cuvtrack_node" name="cuvtrack" output="screen" respawn="true">
      <rosparam command="load" file="$(arg config)"/>
      <param name="robot_id" value="$(arg id)"/>
    </node>
  </group>
</launch>
