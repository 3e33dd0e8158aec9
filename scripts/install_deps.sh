#!/usr/bin/env bash
# Installs every system package tag_amcl needs to build, test and run its
# demo on Debian 12 (ROS 1 from Debian's own packages). Idempotent: packages
# already present are skipped, so a second run costs a dpkg query only.
# Needs root (or sudo) for apt-get.
set -euo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH

PACKAGES=(
  # build and core ROS
  build-essential cmake pkg-config
  ros-core-dev catkin libroscpp-dev librosconsole-dev rosbash
  ros-message-generation ros-message-runtime python3-genmsg python3-gencpp python3-genpy
  libtf2-ros-dev libtf2-geometry-msgs-dev libtf2-eigen-dev libtf2-sensor-msgs-dev
  libmessage-filters-dev libangles-dev pluginlib-dev
  libdiagnostic-updater-dev
  # messages
  ros-std-msgs ros-geometry-msgs ros-nav-msgs ros-sensor-msgs ros-visualization-msgs
  libstd-srvs-dev libstd-msgs-dev libgeometry-msgs-dev libnav-msgs-dev libros-rosgraph-msgs-dev
  libsensor-msgs-dev libvisualization-msgs-dev libdiagnostic-msgs-dev
  python3-std-msgs python3-geometry-msgs python3-nav-msgs python3-sensor-msgs
  python3-diagnostic-msgs python3-tf2-msgs libtf2-msgs-dev python3-std-srvs
  python3-tf2-ros
  # math, images, config
  libeigen3-dev libopencv-dev libyaml-cpp-dev libapriltag-dev
  libcv-bridge-dev libimage-transport-dev image-transport-tools
  # rviz config, panel plugin and its headless screenshot test
  rviz librviz-dev qtbase5-dev xvfb imagemagick x11-utils
  # bags, tests, tools
  librosbag-dev python3-rosbag python3-rostest librostest-dev
  python3-rospy python3-roslaunch
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  python3-matplotlib python3-numpy python3-scipy python3-yaml python3-pytest python3-pil
  time
  # fuzz harnesses (tools/fuzz_all.sh): clang with libFuzzer, ASan and UBSan
  clang libfuzzer-14-dev libclang-rt-14-dev
)

missing=()
for p in "${PACKAGES[@]}"; do
  # dpkg-query prints "install ok installed" only for fully installed packages.
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install_deps: installing ${#missing[@]} missing packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install_deps: done"
