<?xml version="1.0"?>
<!-- edgeloc on any robot with a calibrated stereo pair, wheel odometry (tf odom -> base_link) and
     tf to the camera frames. Everything runs in one nodelet manager: image_proc rectifies both
     cameras, EdgeStereo finds Manhattan edges, the heading and stereo vertical edges, MapFusion
     builds mature local maps, Localization registers them against the global map and publishes
     map -> odom. -->
<launch>
  <!-- Global map (maps/<site>/map.yaml). -->
  <arg name="map" default="$(find edgeloc)/maps/mmw4f/map.yaml"/>
  <!-- Camera namespaces: each has image_raw and camera_info. -->
  <arg name="left_ns" default="/stereo/left"/>
  <arg name="right_ns" default="/stereo/right"/>
  <!-- Frames (REP-105). -->
  <arg name="map_frame" default="map"/>
  <arg name="odom_frame" default="odom"/>
  <arg name="base_frame" default="base_link"/>
  <!-- Rectify with image_proc (set false when the driver already publishes image_rect). -->
  <arg name="rectify" default="true"/>
  <arg name="manager" default="edgeloc_manager"/>
  <arg name="params_dir" default="$(find edgeloc)/launch/params"/>
  <!-- Initial pose; leave initial_pose_known false to start with a global search. -->
  <arg name="initial_pose_known" default="false"/>
  <arg name="initial_x" default="0.0"/>
  <arg name="initial_y" default="0.0"/>
  <arg name="initial_yaw" default="0.0"/>

  <node pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen"
        required="true"/>

  <group if="$(arg rectify)">
    <node pkg="nodelet" type="nodelet" name="rectify_left" ns="$(arg left_ns)"
          args="load image_proc/rectify /$(arg manager)" output="screen">
      <remap from="image_mono" to="image_raw"/>
      <param name="interpolation" value="1"/>
    </node>
    <node pkg="nodelet" type="nodelet" name="rectify_right" ns="$(arg right_ns)"
          args="load image_proc/rectify /$(arg manager)" output="screen">
      <remap from="image_mono" to="image_raw"/>
      <param name="interpolation" value="1"/>
    </node>
  </group>

  <group ns="edgeloc">
    <node pkg="nodelet" type="nodelet" name="edge_stereo"
          args="load edgeloc/EdgeStereo /$(arg manager)" output="screen">
      <rosparam command="load" file="$(arg params_dir)/edge_stereo.yaml"/>
      <param name="base_frame" value="$(arg base_frame)"/>
      <remap from="left/image_rect" to="$(arg left_ns)/image_rect" if="$(arg rectify)"/>
      <remap from="left/image_rect" to="$(arg left_ns)/image_raw" unless="$(arg rectify)"/>
      <remap from="left/camera_info" to="$(arg left_ns)/camera_info"/>
      <remap from="right/image_rect" to="$(arg right_ns)/image_rect" if="$(arg rectify)"/>
      <remap from="right/image_rect" to="$(arg right_ns)/image_raw" unless="$(arg rectify)"/>
      <remap from="right/camera_info" to="$(arg right_ns)/camera_info"/>
    </node>

    <node pkg="nodelet" type="nodelet" name="map_fusion"
          args="load edgeloc/MapFusion /$(arg manager)" output="screen">
      <rosparam command="load" file="$(arg params_dir)/map_fusion.yaml"/>
      <param name="odom_frame" value="$(arg odom_frame)"/>
      <param name="base_frame" value="$(arg base_frame)"/>
    </node>

    <!-- required: when the Localization nodelet fails to load (a map it refuses, a bad
         parameter: its NODELET_FATAL says why) or its manager dies, roslaunch takes the whole
         stack down instead of running on without localization (issue 13). -->
    <node pkg="nodelet" type="nodelet" name="localization" required="true"
          args="load edgeloc/Localization /$(arg manager)" output="screen">
      <rosparam command="load" file="$(arg params_dir)/localization.yaml"/>
      <param name="map_file" value="$(arg map)"/>
      <param name="map_frame" value="$(arg map_frame)"/>
      <param name="odom_frame" value="$(arg odom_frame)"/>
      <param name="base_frame" value="$(arg base_frame)"/>
      <param name="initial_pose_known" value="$(arg initial_pose_known)"/>
      <param name="initial_x" value="$(arg initial_x)"/>
      <param name="initial_y" value="$(arg initial_y)"/>
      <param name="initial_yaw" value="$(arg initial_yaw)"/>
    </node>
  </group>
</launch>
