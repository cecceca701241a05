<!-- The simulator and four robot nodes of the 4 m x 4 m hardware setting on simulated time.
     The simulator reads the scenario; the robots read its team file (cuv team):
       cuv team scenarios/hardware_4x4.json --out /tmp/team.json
       roslaunch cuvtrack demo.launch scenario:=$PWD/scenarios/hardware_4x4.json team:=/tmp/team.json -->
<launch>
  <arg name="scenario"/>
  <arg name="team"/>
  <arg name="duration" default="300"/>
  <arg name="lidar" default="lds01"/>
  <!-- Simulated seconds per wall second (0: as fast as the team goes). -->
  <arg name="rate" default="2"/>
  <param name="use_sim_time" value="true"/>
  <node pkg="cuvtrack" type="cuvtrack_sim_node" name="cuvtrack_sim" output="screen" required="true">
    <param name="scenario" value="$(arg scenario)"/>
    <param name="duration" value="$(arg duration)"/>
    <param name="lidar" value="$(arg lidar)"/>
    <param name="real_time_factor" value="$(arg rate)"/>
  </node>
  <group ns="tb3_0"><node pkg="cuvtrack" type="cuvtrack_node" name="cuvtrack" output="screen">
    <param name="team" value="$(arg team)"/><param name="robot_id" value="0"/><param name="lidar" value="$(arg lidar)"/></node></group>
  <group ns="tb3_1"><node pkg="cuvtrack" type="cuvtrack_node" name="cuvtrack" output="screen">
    <param name="team" value="$(arg team)"/><param name="robot_id" value="1"/><param name="lidar" value="$(arg lidar)"/></node></group>
  <group ns="tb3_2"><node pkg="cuvtrack" type="cuvtrack_node" name="cuvtrack" output="screen">
    <param name="team" value="$(arg team)"/><param name="robot_id" value="2"/><param name="lidar" value="$(arg lidar)"/></node></group>
  <group ns="tb3_3"><node pkg="cuvtrack" type="cuvtrack_node" name="cuvtrack" output="screen">
    <param name="team" value="$(arg team)"/><param name="robot_id" value="3"/><param name="lidar" value="$(arg lidar)"/></node></group>
</launch>
