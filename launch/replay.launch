<?xml version="1.0"?>
<!-- The B21 stack on a recorded bag (from a B21 or from `rosrun edgeloc simulate`) under sim time.
     Example: roslaunch edgeloc replay.launch bag:=$PWD/run.bag rviz:=true -->
<launch>
  <arg name="bag"/>
  <arg name="map" default="$(find edgeloc)/maps/mmw4f/map.yaml"/>
  <arg name="calib_dir" default="$(find edgeloc)/calib/b21"/>
  <arg name="rate" default="1.0"/>
  <arg name="rviz" default="false"/>
  <arg name="record" default=""/>
  <arg name="initial_pose_known" default="false"/>
  <arg name="initial_x" default="0.0"/>
  <arg name="initial_y" default="0.0"/>
  <arg name="initial_yaw" default="0.0"/>
  <arg name="params_dir" default="$(find edgeloc)/launch/params"/>

  <param name="/use_sim_time" value="true"/>
  <include file="$(find edgeloc)/launch/b21.launch">
    <arg name="map" value="$(arg map)"/>
    <arg name="calib_dir" value="$(arg calib_dir)"/>
    <arg name="initial_pose_known" value="$(arg initial_pose_known)"/>
    <arg name="initial_x" value="$(arg initial_x)"/>
    <arg name="initial_y" value="$(arg initial_y)"/>
    <arg name="initial_yaw" value="$(arg initial_yaw)"/>
    <arg name="params_dir" value="$(arg params_dir)"/>
  </include>
  <!-- -d gives the nodelets time to load and subscribe before the first message. -->
  <node pkg="rosbag" type="play" name="player" required="true" output="screen"
        args="--clock -d 2 -r $(arg rate) -q $(arg bag)"/>
  <node pkg="rosbag" type="record" name="recorder" if="$(eval record != '')"
        args="-O $(arg record) /edgeloc/pose /edgeloc/diagnostics /ground_truth/pose /ground_truth/world /b21/odom /tf /tf_static"/>
  <node pkg="edgeloc" type="pose_to_path.py" name="ground_truth_path" if="$(arg rviz)"/>
  <include file="$(find edgeloc)/launch/rviz.launch" if="$(arg rviz)"/>
</launch>
