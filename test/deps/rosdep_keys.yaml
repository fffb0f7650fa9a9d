# The rosdep keys of package.xml and the Debian 12 packages rosdep resolves them to, copied from
# 0.22.1-7: the ROS packages as Debian packages them) and ros/rosdistro's rosdep/base.yaml and
# rosdep/python.yaml (commit 8468e88c, 2026-08-22: system libraries and Python modules), which
# installed, checks it against debian.yaml). Update it when package.xml gains a key.
dynamic_reconfigure: [libdynamic-reconfigure-config-init-mutex-dev, python3-dynamic-reconfigure]  # debian.yaml
camera_calibration_parsers: [camera-calibration-parsers-tools, libcamera-calibration-parsers-dev, python3-camera-calibration-parsers]  # debian.yaml
catkin: [catkin, libgtest-dev, libgmock-dev]  # debian.yaml
clang-format: [clang-format]  # base.yaml
cv_bridge: [libcv-bridge-dev, python3-cv-bridge]  # debian.yaml
diagnostic_msgs: [libdiagnostic-msgs-dev, python3-diagnostic-msgs, ros-diagnostic-msgs]  # debian.yaml
eigen: [libeigen3-dev]  # base.yaml
geometry_msgs: [libgeometry-msgs-dev, python3-geometry-msgs, ros-geometry-msgs]  # debian.yaml
gtest: [libgtest-dev]  # base.yaml
image_proc: [libimage-proc-dev, python3-image-proc, ros-image-proc]  # debian.yaml
image_transport: [image-transport-tools, libimage-transport-dev]  # debian.yaml
imagemagick: [imagemagick]  # base.yaml
libopencv-dev: [libopencv-dev]  # base.yaml
message_filters: [libmessage-filters-dev, python3-message-filters]  # debian.yaml
message_generation: [ros-message-generation]  # debian.yaml
message_runtime: [ros-message-runtime]  # debian.yaml
mrpt: [libmrpt-dev]  # base.yaml
nav_msgs: [libnav-msgs-dev, python3-nav-msgs, ros-nav-msgs]  # debian.yaml
nodelet: [libnodelet-dev, libnodeletlib-dev, python3-nodelet]  # debian.yaml
pkg-config: [pkg-config]  # base.yaml
pluginlib: [pluginlib-dev]  # debian.yaml
python3-matplotlib: [python3-matplotlib]  # python.yaml
python3-numpy: [python3-numpy]  # python.yaml
python3-opencv: [python3-opencv]  # python.yaml
python3-yaml: [python3-yaml]  # python.yaml
robot_state_publisher: [librobot-state-publisher-dev, ros-robot-state-publisher]  # debian.yaml
rosbag: [librosbag-dev, python3-rosbag]  # debian.yaml
rosbash: [rosbash]  # debian.yaml
roscpp: [libroscpp-dev, libroscpp-core-dev]  # debian.yaml
roslaunch: [python3-roslaunch]  # debian.yaml
rosparam: [python3-rosparam]  # debian.yaml
rospy: [python3-rospy]  # debian.yaml
rosservice: [python3-rosservice]  # debian.yaml
rostest: [librostest-dev, python3-rostest]  # debian.yaml
rostopic: [python3-rostopic]  # debian.yaml
rosunit: [python3-rosunit]  # debian.yaml
rviz: [rviz, librviz-dev]  # debian.yaml
sensor_msgs: [libsensor-msgs-dev, python3-sensor-msgs, ros-sensor-msgs]  # debian.yaml
std_msgs: [libstd-msgs-dev, python3-std-msgs, ros-std-msgs]  # debian.yaml
std_srvs: [libstd-srvs-dev, python3-std-srvs, ros-std-srvs]  # debian.yaml
tf2: [libtf2-dev, python3-tf2]  # debian.yaml
tf2_eigen: [libtf2-eigen-dev]  # debian.yaml
tf2_geometry_msgs: [libtf2-geometry-msgs-dev, python3-tf2-geometry-msgs]  # debian.yaml
tf2_msgs: [libtf2-msgs-dev, python3-tf2-msgs, ros-tf2-msgs]  # debian.yaml
tf2_ros: [libtf2-ros-dev, python3-tf2-ros]  # debian.yaml
visp: [libvisp-dev, python3-vispy]  # debian.yaml
visualization_msgs: [libvisualization-msgs-dev, python3-visualization-msgs, ros-visualization-msgs]  # debian.yaml
xvfb: [xvfb]  # base.yaml
yaml-cpp: [libyaml-cpp-dev]  # base.yaml
