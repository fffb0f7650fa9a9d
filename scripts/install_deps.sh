#!/usr/bin/env bash
# Installs the Debian 12 packages edgeloc needs (Debian's own ROS 1, OpenCV, MRPT, ViSP).
# Idempotent: packages already present are skipped; apt-get update runs at most once.
# Run as root (or with sudo available) on Debian 12 (bookworm).
# Every command that README.md and docs/ show runs after it (test/deps/deps_check.py checks each
# one's --help and that its Debian package is listed here), and every rosdep key of package.xml
# maps to a package listed here. evo (PyPI, docs/trajectories.md) is `make evo`
# (scripts/install_evo.sh).
set -euo pipefail

PKGS=(
  build-essential cmake ninja-build libgtest-dev pkg-config clang-format
  catkin libroscpp-dev rosout python3-roslaunch python3-rostest librostest-dev rospack-tools rosbash
  python3-rospy python3-rosservice python3-rostopic python3-rosnode python3-rosparam
  python3-std-srvs python3-rosunit python3-venv
  ros-message-generation ros-message-runtime
  ros-std-msgs libstd-msgs-dev ros-geometry-msgs libgeometry-msgs-dev ros-sensor-msgs libsensor-msgs-dev
  ros-nav-msgs libnav-msgs-dev ros-stereo-msgs libstereo-msgs-dev ros-visualization-msgs libvisualization-msgs-dev
  ros-std-srvs libstd-srvs-dev ros-diagnostic-msgs libdiagnostic-msgs-dev
  libnodeletlib-dev libnodeletlib-tools pluginlib-dev
  libtf2-dev libtf2-ros-dev libtf2-msgs-dev libtf2-eigen-dev libtf2-geometry-msgs-dev python3-tf2-ros
  libcv-bridge-dev libimage-transport-dev libmessage-filters-dev
  libcamera-info-manager-dev libcamera-calibration-parsers-dev
  librosbag-dev python3-rosbag python3-sensor-msgs python3-nav-msgs python3-geometry-msgs
  libdynamic-reconfigure-config-init-mutex-dev python3-dynamic-reconfigure
  rviz ros-robot-state-publisher ros-image-proc libimage-proc-dev
  libopencv-dev libeigen3-dev libyaml-cpp-dev
  libmrpt-maps-dev libmrpt-ros1bridge-dev libmrpt-opengl-dev
  libvisp-dev
  python3-matplotlib python3-numpy python3-yaml python3-opencv python3-cv-bridge python3-message-filters
  xvfb x11-apps imagemagick
)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then SUDO="sudo"; else
    echo "install_deps: not root and no sudo; install these packages by hand: ${PKGS[*]}" >&2
    exit 1
  fi
fi

missing=()
for p in "${PKGS[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#PKGS[@]} packages present"
  exit 0
fi

echo "install_deps: installing ${#missing[@]} packages: ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install_deps: done"
