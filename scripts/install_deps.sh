#!/usr/bin/env bash
# Installs every system package tag_amcl needs to build, test and run its
# demo. Idempotent: packages already present are skipped, so a second run
# costs a dpkg query only. Needs root (or sudo) for apt-get.
#
# Debian 12: ROS 1 from Debian's own packages (ROS_PACKAGES below).
# A machine with ROS Noetic in /opt/ros/noetic (Ubuntu 20.04): package.xml's
# keys through `rosdep install --from-paths . --ignore-src`, and apt-get for
# the tools only (SYSTEM_PACKAGES); Debian's ROS packages are never installed
# beside Noetic's. INSTALL_DEPS_DRY_RUN=1 prints the plan instead of running
# it; TAG_AMCL_NOETIC_PREFIX names another Noetic prefix (tests).
# Usage: scripts/install_deps.sh [--pcl] [--lint]
#   --pcl (or INSTALL_DEPS_PCL=1) adds PCL_PACKAGES, for benchmarks/
#   pcl_comparison_bench only (`make pcl-bench`); never installed otherwise.
#   --lint (or INSTALL_DEPS_LINT=1) adds LINT_PACKAGES, for `make lint` only.
set -euo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
NOETIC="${TAG_AMCL_NOETIC_PREFIX:-/opt/ros/noetic}"
DRY_RUN="${INSTALL_DEPS_DRY_RUN:-0}"
WITH_PCL="${INSTALL_DEPS_PCL:-0}"
WITH_LINT="${INSTALL_DEPS_LINT:-0}"
for arg in "$@"; do
  case "$arg" in
    --pcl) WITH_PCL=1 ;;
    --lint) WITH_LINT=1 ;;
    *) echo "install_deps: unknown argument '$arg' (usage: install_deps.sh [--pcl] [--lint])" >&2; exit 2 ;;
  esac
done

# Debian's ROS 1 and the libraries package.xml names (rosdep's keys on Noetic).
ROS_PACKAGES=(
  ros-core-dev catkin libroscpp-dev librosconsole-dev rosbash
  ros-message-generation ros-message-runtime python3-genmsg python3-gencpp python3-genpy
  libtf2-ros-dev libtf2-geometry-msgs-dev libtf2-eigen-dev libtf2-sensor-msgs-dev
  libmessage-filters-dev libangles-dev pluginlib-dev
  libdiagnostic-updater-dev
  libdynamic-reconfigure-config-init-mutex-dev python3-dynamic-reconfigure
  # messages
  ros-std-msgs ros-geometry-msgs ros-nav-msgs ros-sensor-msgs ros-visualization-msgs
  libstd-srvs-dev libstd-msgs-dev libgeometry-msgs-dev libnav-msgs-dev libros-rosgraph-msgs-dev
  libsensor-msgs-dev libvisualization-msgs-dev libdiagnostic-msgs-dev
  python3-std-msgs python3-geometry-msgs python3-nav-msgs python3-sensor-msgs
  python3-diagnostic-msgs python3-tf2-msgs libtf2-msgs-dev python3-std-srvs
  python3-tf2-ros
  # math, images, config
  libeigen3-dev libopencv-dev libyaml-cpp-dev libapriltag-dev libpng-dev
  libcv-bridge-dev libimage-transport-dev image-transport-tools
  # rviz and its panel plugin
  rviz librviz-dev qtbase5-dev
  # bags, tests
  librosbag-dev python3-rosbag python3-rostest librostest-dev
  python3-rospy python3-roslaunch
  libgtest-dev libgmock-dev googletest
  python3-numpy python3-yaml python3-pil
  # `catkin build` (scripts/catkin_tools_check.sh, make catkin-tools; Noetic: python3-catkin-tools)
  catkin-tools
)
# Tools that are no ROS package: the same on Debian and on a Noetic machine.
SYSTEM_PACKAGES=(
  build-essential cmake pkg-config time
  # the headless rviz tests
  xvfb imagemagick x11-utils
  # benchmarks, experiments, the Python tool tests
  libbenchmark-dev python3-matplotlib python3-scipy python3-pytest
  # scripts/portability_check.sh (a Debian 11 root, make portability)
  debootstrap
  # scripts/colcon_check.sh (colcon from PyPI in a venv, make colcon)
  python3-venv
)
# Fuzz harnesses (tools/fuzz_all.sh): clang with libFuzzer, ASan and UBSan (Debian 12's clang 14).
FUZZ_PACKAGES=(clang libfuzzer-14-dev libclang-rt-14-dev)
# PCL, for benchmarks/pcl_comparison_bench.cpp only (our nearest-neighbour,
# voxel and clustering code against PCL's): only with --pcl. The package
# itself does not use PCL and package.xml does not name it: libpcl-dev
# brings about 230 more Debian packages (VTK, Qt OpenGL, all of Boost; 114 MB
# download, 691 MB installed on Debian 12) into every install and CI run.
PCL_PACKAGES=(libpcl-dev)
# clang-format and clang-tidy 14 (Debian 12's), for scripts/lint.sh (`make lint`) only:
# .clang-format and .clang-tidy are written for version 14.
LINT_PACKAGES=(clang-format clang-tidy)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
run() {
  if [ "$DRY_RUN" = 1 ]; then echo "install_deps: would run: $*"; else "$@"; fi
}

if [ -f "$NOETIC/setup.bash" ]; then
  echo "install_deps: ROS Noetic at $NOETIC: package.xml through rosdep, no Debian ROS packages"
  PACKAGES=("${SYSTEM_PACKAGES[@]}" python3-rosdep)
  NOETIC_MODE=1
else
  PACKAGES=("${ROS_PACKAGES[@]}" "${SYSTEM_PACKAGES[@]}" "${FUZZ_PACKAGES[@]}")
  NOETIC_MODE=0
fi
if [ "$WITH_PCL" = 1 ]; then PACKAGES+=("${PCL_PACKAGES[@]}"); fi
if [ "$WITH_LINT" = 1 ]; then PACKAGES+=("${LINT_PACKAGES[@]}"); fi

if [ "$DRY_RUN" = 1 ]; then echo "install_deps: packages: ${PACKAGES[*]}"; fi
missing=()
for p in "${PACKAGES[@]}"; do
  # dpkg-query prints "install ok installed" only for fully installed packages.
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#PACKAGES[@]} packages present"
else
  echo "install_deps: installing ${#missing[@]} missing packages: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  run $SUDO apt-get update -qq
  run $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

if [ "$NOETIC_MODE" = 1 ]; then
  if [ "$DRY_RUN" != 1 ]; then
    set +u
    # shellcheck disable=SC1091
    source "$NOETIC/setup.bash"
    set -u
  fi
  if [ ! -d /etc/ros/rosdep/sources.list.d ]; then run $SUDO rosdep init; fi
  if [ "$DRY_RUN" = 1 ] || ! rosdep check --from-paths "$ROOT" --ignore-src --rosdistro noetic >/dev/null 2>&1; then
    run rosdep update --rosdistro noetic
    run rosdep install --from-paths "$ROOT" --ignore-src --rosdistro noetic -y
  else
    echo "install_deps: rosdep: every package.xml key installed"
  fi
fi
echo "install_deps: done"
