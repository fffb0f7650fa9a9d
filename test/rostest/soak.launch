<?xml version="1.0"?>
<!-- The soak of issue 13 (scripts/soak.sh): the B21 stack (b21.launch) under sim time with one
     bag replayed in a loop (every pass is a time jump back: the stack resets and relocalizes). -->
<launch>
  <arg name="bag"/>
  <arg name="rate" default="1.0"/>
  <arg name="map" default="$(find edgeloc)/maps/mmw4f/map.yaml"/>
  <arg name="initial_x" default="1.0"/>
  <arg name="initial_y" default="1.0"/>
  <param name="/use_sim_time" value="true"/>
  <include file="$(find edgeloc)/launch/b21.launch">
    <arg name="map" value="$(arg map)"/>
    <arg name="initial_pose_known" value="true"/>
    <arg name="initial_x" value="$(arg initial_x)"/>
    <arg name="initial_y" value="$(arg initial_y)"/>
  </include>
  <node pkg="rosbag" type="play" name="player" args="--clock -d 3 -r $(arg rate) -q -l $(arg bag)"
        required="true"/>
</launch>
