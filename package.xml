<?xml version="1.0"?>
<package format="2">
  <name>edgeloc</name>
  <version>0.1.0</version>
  <description>
    Continuous vision-based localization for indoor robots from Manhattan edges, vanishing-point
    heading and stereo vertical edges registered against a known global map (after Lam, CUHK 1999),
    with a stereo B21 simulator and a ViSP calibration suite.
  </description>
  <maintainer email="edgeloc@example.org">edgeloc developers</maintainer>
  <license>BSD-3-Clause</license>

  <!-- Every dependency under its rosdep key, so that rosdep install (from-paths ., ignore-src)
       installs what the build, the tools and the tests need (scripts/install_deps.sh installs
       the same packages and more: test/deps/deps_check.py checks that each key below maps to a
       Debian package it installs, and that CMakeLists.txt finds nothing undeclared here). -->
  <buildtool_depend>catkin</buildtool_depend>

  <!-- ROS packages (Debian's own ROS 1: rosdep's debian.yaml from python3-rosdep2). -->
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_eigen</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>cv_bridge</depend>
  <depend>image_transport</depend>
  <depend>message_filters</depend>
  <depend>camera_calibration_parsers</depend>
  <depend>rosbag</depend>
  <depend>dynamic_reconfigure</depend>
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>

  <!-- System libraries (rosdep's base.yaml keys). -->
  <depend>eigen</depend>
  <depend>libopencv-dev</depend>
  <depend>yaml-cpp</depend>
  <!-- The `mrpt` key is all of MRPT (libmrpt-dev); the build uses mrpt-maps, mrpt-opengl and
       mrpt-ros1bridge, which is what scripts/install_deps.sh installs. -->
  <depend>mrpt</depend>
  <!-- Debian's rosdep maps `visp` to libvisp-dev (and python3-vispy, an unrelated plotting
       library, which the project does not need). -->
  <depend>visp</depend>
  <build_depend>pkg-config</build_depend>

  <!-- Run time: the launch files, the README's commands, the Python scripts. -->
  <exec_depend>image_proc</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>rosbash</exec_depend>
  <exec_depend>rosservice</exec_depend>
  <exec_depend>rostopic</exec_depend>
  <exec_depend>rosparam</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-opencv</exec_depend>
  <!-- The demo's headless rviz screenshot (x11-apps, for xwd, has no rosdep key). -->
  <exec_depend>xvfb</exec_depend>
  <exec_depend>imagemagick</exec_depend>

  <!-- Tests. -->
  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>clang-format</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
