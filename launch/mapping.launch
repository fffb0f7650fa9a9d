<?xml version="1.0"?>
<!-- A mapping drive (issue 16, docs/mapping.md "Live mapping"): the stack of localization.launch
     (image_proc, EdgeStereo, MapFusion) with the Mapping nodelet instead of Localization. From
     the plan's walls and the known start it learns the building's vertical edges while the
     robot drives; `rosservice call /edgeloc/mapping/save_map` writes them with the walls to
     map_out. On the B21 (b21:=true, the default) robot_state_publisher builds the camera chain
     from calib_dir/head.yaml as b21.launch does.
     Live:  roslaunch edgeloc mapping.launch walls_file:=$PWD/plan_map.yaml initial_x:=1.0
              initial_y:=1.0 initial_yaw:=0.0 map_out:=$PWD/map.yaml
     A recorded drive: the same with bag:=$PWD/run.bag (sim time; rosbag play publishes the
     clock; the launch stays up when the bag ends, for the service call), or the same with
     use_sim_time:=true and rosbag play, clock option on, started yourself. -->
<launch>
  <!-- The building's walls: a map.yaml (plan_to_map's output; its edges are ignored). -->
  <arg name="walls_file"/>
  <!-- The robot's pose at the start of the drive, in the plan's frame [m, m, rad]. -->
  <arg name="initial_x"/>
  <arg name="initial_y"/>
  <arg name="initial_yaw"/>
  <!-- Where ~save_map writes; empty: $ROS_HOME/edgeloc_learned_map.yaml (~/.ros/...). -->
  <arg name="map_out" default=""/>
  <!-- A recorded drive to replay under sim time (empty: live sensors). -->
  <arg name="bag" default=""/>
  <arg name="rate" default="1.0"/>
  <arg name="use_sim_time" default="$(eval bag != '')"/>
  <arg name="b21" default="true"/>
  <arg name="calib_dir" default="$(find edgeloc)/calib/b21"/>
  <arg name="ptu_state_topic" default="/ptu/state"/>
  <arg name="left_ns" default="/stereo/left"/>
  <arg name="right_ns" default="/stereo/right"/>
  <arg name="map_frame" default="map"/>
  <arg name="odom_frame" default="odom"/>
  <arg name="base_frame" default="base_link"/>
  <arg name="rectify" default="true"/>
  <!-- MapFusion's mature local map is for rviz only here: the Mapper reads the local maps. -->
  <arg name="map_fusion" default="true"/>
  <arg name="manager" default="edgeloc_manager"/>
  <arg name="params_dir" default="$(find edgeloc)/launch/params"/>

  <param name="/use_sim_time" value="true" if="$(arg use_sim_time)"/>

  <group if="$(arg b21)">
    <param name="robot_description"
           command="/usr/bin/python3 $(find edgeloc)/scripts/b21_urdf.py $(arg calib_dir)/head.yaml"/>
    <node pkg="robot_state_publisher" type="robot_state_publisher" name="b21_state_publisher">
      <remap from="joint_states" to="$(arg ptu_state_topic)"/>
      <param name="publish_frequency" value="20.0"/>
    </node>
  </group>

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

    <node pkg="nodelet" type="nodelet" name="map_fusion" if="$(arg map_fusion)"
          args="load edgeloc/MapFusion /$(arg manager)" output="screen">
      <rosparam command="load" file="$(arg params_dir)/map_fusion.yaml"/>
      <param name="odom_frame" value="$(arg odom_frame)"/>
      <param name="base_frame" value="$(arg base_frame)"/>
    </node>

    <!-- required: a plan it refuses or a missing parameter (its NODELET_FATAL says why) takes
         the stack down rather than driving a mapping run that learns nothing. Topics:
         ~learned_edges (MarkerArray), ~path (Path), tf map -> odom; service ~save_map. -->
    <node pkg="nodelet" type="nodelet" name="mapping" required="true"
          args="load edgeloc/Mapping /$(arg manager)" output="screen">
      <rosparam command="load" file="$(arg params_dir)/mapping.yaml"/>
      <!-- The wall model (wall_* keys) of the localizer's observation model. -->
      <rosparam command="load" file="$(arg params_dir)/localization.yaml" ns="model"/>
      <param name="walls_file" value="$(arg walls_file)"/>
      <param name="initial_x" value="$(arg initial_x)"/>
      <param name="initial_y" value="$(arg initial_y)"/>
      <param name="initial_yaw" value="$(arg initial_yaw)"/>
      <param name="map_out" value="$(arg map_out)"/>
      <param name="map_frame" value="$(arg map_frame)"/>
      <param name="odom_frame" value="$(arg odom_frame)"/>
      <param name="base_frame" value="$(arg base_frame)"/>
    </node>
  </group>

  <!-- -d gives the nodelets time to load and subscribe before the first message. -->
  <node pkg="rosbag" type="play" name="player" if="$(eval bag != '')" output="screen"
        args="--clock -d 2 -r $(arg rate) -q $(arg bag)"/>
</launch>
