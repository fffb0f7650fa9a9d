<?xml version="1.0"?>
<!-- Drive the B21 and its pan-tilt unit from the keyboard and record every sensor topic to a bag
     (thesis A.5), so users make their own recordings to replay with replay.launch.
     Example: roslaunch edgeloc teleop_record.launch bag:=$HOME/corridor.bag
     The robot's drivers (rflex b21, ptu46, the stereo cameras) must already run. -->
<launch>
  <arg name="bag" default="$(env HOME)/edgeloc_recording.bag"/>
  <arg name="calib_dir" default="$(find edgeloc)/calib/b21"/>
  <arg name="terminal" default="xterm -e"/>
  <param name="robot_description"
         command="/usr/bin/python3 $(find edgeloc)/scripts/b21_urdf.py $(arg calib_dir)/head.yaml"/>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="b21_state_publisher">
    <remap from="joint_states" to="/ptu/state"/>
  </node>
  <node pkg="edgeloc" type="teleop_keyboard.py" name="teleop" output="screen"
        launch-prefix="$(arg terminal)"/>
  <node pkg="rosbag" type="record" name="recorder" output="screen"
        args="--lz4 -O $(arg bag) /stereo/left/image_raw /stereo/left/camera_info
              /stereo/right/image_raw /stereo/right/camera_info /b21/odom /ptu/state /tf /tf_static"/>
</launch>
