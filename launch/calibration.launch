<?xml version="1.0"?>
<!-- Calibration data capture on the B21 (thesis A.5), from the live cameras or from a bag:
     saves the images of a still pattern (and the pan-tilt angles of each station, stations.txt)
     into out_dir, ready for calibrate_intrinsics, calibrate_stereo (stereo:=true) and
     calibrate_wheel_eye (its pan-tilt pose file); docs/calibration.md gives the commands.
     Examples: roslaunch edgeloc calibration.launch stereo:=true out_dir:=$HOME/calib_capture
               roslaunch edgeloc calibration.launch bag:=$PWD/calib.bag -->
<launch>
  <arg name="out_dir" default="$(env HOME)/edgeloc_calibration"/>
  <arg name="bag" default=""/>
  <arg name="left_image" default="/stereo/left/image_raw"/>
  <arg name="right_image" default="/stereo/right/image_raw"/>
  <arg name="pattern" default="chessboard"/>
  <arg name="size" default="9x6"/>
  <arg name="stereo" default="false"/>
  <param name="/use_sim_time" value="true" if="$(eval bag != '')"/>
  <node pkg="rosbag" type="play" name="player" args="--clock -q $(arg bag)" if="$(eval bag != '')"/>
  <node pkg="edgeloc" type="calibration_capture.py" name="calibration_capture" output="screen">
    <remap from="left/image" to="$(arg left_image)"/>
    <remap from="right/image" to="$(arg right_image)"/>
    <param name="out_dir" value="$(arg out_dir)"/>
    <param name="pattern" value="$(arg pattern)"/>
    <param name="size" value="$(arg size)"/>
    <param name="stereo" value="$(arg stereo)"/>
  </node>
</launch>
