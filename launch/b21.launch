<?xml version="1.0"?>
<!-- edgeloc on the legacy RWI B21: the rflex `b21` node gives /b21/odom and tf odom -> base_link,
     the ptu46 node gives /ptu/state joint states, the stereo head gives /stereo/{left,right}.
     robot_state_publisher builds base_link -> ptu -> cameras from a URDF generated from the
     calibration (calib_dir/head.yaml); the cameras' camera_info comes from calib_dir/left.yaml and
     right.yaml (load them in the camera drivers). Start the robot's drivers first, then this. -->
<launch>
  <arg name="map" default="$(find edgeloc)/maps/mmw4f/map.yaml"/>
  <arg name="calib_dir" default="$(find edgeloc)/calib/b21"/>
  <arg name="left_ns" default="/stereo/left"/>
  <arg name="right_ns" default="/stereo/right"/>
  <!-- The ptu46 node's joint states. -->
  <arg name="ptu_state_topic" default="/ptu/state"/>
  <arg name="odom_frame" default="odom"/>
  <arg name="base_frame" default="base_link"/>
  <arg name="initial_pose_known" default="false"/>
  <arg name="initial_x" default="0.0"/>
  <arg name="initial_y" default="0.0"/>
  <arg name="initial_yaw" default="0.0"/>
  <arg name="params_dir" default="$(find edgeloc)/launch/params"/>

  <param name="robot_description"
         command="/usr/bin/python3 $(find edgeloc)/scripts/b21_urdf.py $(arg calib_dir)/head.yaml"/>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="b21_state_publisher">
    <remap from="joint_states" to="$(arg ptu_state_topic)"/>
    <param name="publish_frequency" value="20.0"/>
  </node>

  <include file="$(find edgeloc)/launch/localization.launch">
    <arg name="map" value="$(arg map)"/>
    <arg name="left_ns" value="$(arg left_ns)"/>
    <arg name="right_ns" value="$(arg right_ns)"/>
    <arg name="odom_frame" value="$(arg odom_frame)"/>
    <arg name="base_frame" value="$(arg base_frame)"/>
    <arg name="initial_pose_known" value="$(arg initial_pose_known)"/>
    <arg name="initial_x" value="$(arg initial_x)"/>
    <arg name="initial_y" value="$(arg initial_y)"/>
    <arg name="initial_yaw" value="$(arg initial_yaw)"/>
    <arg name="params_dir" value="$(arg params_dir)"/>
  </include>
</launch>
