#!/usr/bin/env bash
# The Noetic toolchain check (issue 15, item 6): builds tag_amcl and runs its
# unit tests in a Debian 11 "bullseye" root, the generation of Ubuntu 20.04 +
# ROS Noetic (GCC 10, OpenCV 4.5, Eigen 3.3.9, yaml-cpp 0.6, Boost 1.74,
# CMake 3.18, Python 3.9; Noetic: GCC 9, OpenCV 4.2, Eigen 3.3.7, Python 3.8).
#
#   1. debootstrap --variant=minbase bullseye into PORTABILITY_ROOT
#      (default build/portability/bullseye); an existing root is reused, so
#      only the first run bootstraps (about 40 s, then ~4 min of apt-get);
#   2. apt-get inside it of install_deps.sh's ROS_PACKAGES and
#      SYSTEM_PACKAGES (read from that script, minus DROPPED below); packages
#      already there are skipped;
#   3. a copy of the source (no build/, no .git) in /src/tag_amcl of the root,
#      ../shared bind-mounted read-only beside it as /src/shared, built in the
#      catkin workspace /ws with catkin_make (Release, tests on, Python 3);
#   4. every gtest of test/unit (and the fuzz corpus replay) and
#      `python3 -m pytest test/tools -q`, counted from their JUnit files.
# Prints the elapsed time and a last line "N passed, N failed"; exits non-zero
# on a failure. proc, dev and the shared bind mount are unmounted on every
# exit path. Needs root (re-runs itself under sudo). Long: not in `make test`.
set -euo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
CHROOT="${PORTABILITY_ROOT:-$ROOT/build/portability/bullseye}"
MIRROR="${PORTABILITY_MIRROR:-http://deb.debian.org/debian}"
SHARED="${PORTABILITY_SHARED:-$(cd "$ROOT/.." && pwd)/shared}"
JOBS="${PORTABILITY_JOBS:-2}"
START=$(date +%s)

if [ "$(id -u)" -ne 0 ]; then exec sudo -E bash "$0" "$@"; fi

# What install_deps.sh installs that does not go into the bullseye root:
# - FUZZ_PACKAGES (clang, libfuzzer-14-dev, libclang-rt-14-dev) are not in
#   ROS_PACKAGES/SYSTEM_PACKAGES and are not read: bullseye has clang 11, no
#   clang-14 packages, and the fuzz harnesses are not built here;
# - xvfb, imagemagick, x11-utils: bullseye has them, but only the headless
#   rviz rostests and test_install_space.py use them, which do not run here.
# Every other package of the two lists exists in bullseye under the same name
# (checked with apt-cache show in the root).
# - libapriltag-dev: bullseye's is 0.10.0, a 2019 snapshot older than the
#   apriltag 3.2.0 that Noetic releases (ros-noetic-apriltag): another corner
#   order and homography convention (the real-image corner test misses by
#   24-48 px), and its detector aborts with "free(): invalid pointer" in the
#   Hamming-filter, corner-refiner and fuzz-replay tests. The root builds
#   Debian 12's apriltag 3.3.0 from its source package into /usr/local instead.
# - debootstrap: the host's tool for making this root, not needed inside it;
#   python3-venv: the host's for scripts/colcon_check.sh, likewise.
# - catkin-tools: not in bullseye (Debian has it from 12 on); only
#   scripts/catkin_tools_check.sh uses it, on the host.
DROPPED=(xvfb imagemagick x11-utils libapriltag-dev debootstrap python3-venv catkin-tools)
# What the root needs beyond the two lists: bullseye's librviz-dev exports
# -lOpenGL to its users without depending on libopengl-dev (linking the rviz
# panel fails with "cannot find -lOpenGL"); Noetic's ros-noetic-rviz and
# Debian 12 bring it in.
EXTRA=(libopengl-dev)

elapsed() { echo "portability_check: elapsed $(( $(date +%s) - START )) s"; }
fail() {  # a step that is no test failed: one line, a count, non-zero
  echo "portability_check: $*"
  elapsed
  echo "0 passed, 1 failed"
  exit 1
}

MOUNTS=()
cleanup() {
  local i
  for (( i=${#MOUNTS[@]}-1; i>=0; i-- )); do
    umount "${MOUNTS[$i]}" 2>/dev/null || umount -l "${MOUNTS[$i]}" 2>/dev/null || true
  done
  MOUNTS=()
}
trap cleanup EXIT
trap 'exit 130' INT TERM
mount_into() {  # mount_into TARGET mount-arguments...
  local target="$1"; shift
  mkdir -p "$target"
  mount "$@" "$target"
  MOUNTS+=("$target")
}

# Mounts a killed earlier run left behind (a later `rm -rf build` must never
# descend into a bind mount of /dev).
if [ -d "$CHROOT" ]; then
  for m in $(awk -v r="$(realpath "$CHROOT")" 'index($2, r "/") == 1 {print $2}' /proc/mounts | sort -r); do
    echo "portability_check: unmounting $m left by an earlier run"
    umount "$m" || umount -l "$m"
  done
fi

# 1. The root.
if ! command -v debootstrap >/dev/null; then
  echo "portability_check: installing debootstrap on the host"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends debootstrap
fi
if [ -x "$CHROOT/usr/bin/apt-get" ] && [ -f "$CHROOT/etc/debian_version" ]; then
  echo "portability_check: reusing $CHROOT (Debian $(cat "$CHROOT/etc/debian_version"))"
else
  echo "portability_check: debootstrap bullseye into $CHROOT"
  mkdir -p "$(dirname "$CHROOT")"
  rm -rf "$CHROOT.partial"
  # Into a side folder first: a root that is there is a complete one.
  nice -n 10 debootstrap --variant=minbase bullseye "$CHROOT.partial" "$MIRROR" \
    > "$(dirname "$CHROOT")/debootstrap.log" 2>&1 \
    || { tail -20 "$(dirname "$CHROOT")/debootstrap.log"; fail "debootstrap failed"; }
  mv "$CHROOT.partial" "$CHROOT"
fi

mount_into "$CHROOT/proc" -t proc proc
mount_into "$CHROOT/dev" --bind /dev
mount_into "$CHROOT/dev/pts" --bind /dev/pts
cp -L /etc/resolv.conf "$CHROOT/etc/resolv.conf" 2>/dev/null || true
in_root() { chroot "$CHROOT" /usr/bin/env -i PATH=/usr/bin:/bin:/usr/sbin:/sbin HOME=/root \
  LANG=C.UTF-8 DEBIAN_FRONTEND=noninteractive /bin/bash -c "$1"; }

# 2. The dependencies, from install_deps.sh's two lists.
mapfile -t PACKAGES < <(bash -c 'eval "$(sed -n "/^ROS_PACKAGES=(/,/^)/p; /^SYSTEM_PACKAGES=(/,/^)/p" "$1")"
  printf "%s\n" "${ROS_PACKAGES[@]}" "${SYSTEM_PACKAGES[@]}"' _ "$ROOT/scripts/install_deps.sh")
[ ${#PACKAGES[@]} -gt 30 ] || fail "could not read the package lists of scripts/install_deps.sh"
WANTED=()
for p in "${PACKAGES[@]}"; do
  [[ " ${DROPPED[*]} " == *" $p "* ]] || WANTED+=("$p")
done
WANTED+=("${EXTRA[@]}")
missing=$(in_root "for p in ${WANTED[*]}; do dpkg-query -W -f='\${Status}' \$p 2>/dev/null | grep -q 'install ok installed' || echo \$p; done")
if [ -z "$missing" ]; then
  echo "portability_check: all ${#WANTED[@]} packages present in the root"
else
  echo "portability_check: installing $(echo "$missing" | wc -w) packages in the root"
  in_root "apt-get update -qq && nice -n 10 apt-get install -y -qq --no-install-recommends $(echo $missing)" \
    > "$(dirname "$CHROOT")/apt.log" 2>&1 \
    || { tail -20 "$(dirname "$CHROOT")/apt.log"; fail "apt-get in the root failed"; }
fi
# libapriltag 3.3.0 from Debian 12's source package (see DROPPED above), once.
if ! in_root "pkg-config --exists 'apriltag >= 3'"; then
  echo "portability_check: building libapriltag 3.3.0 (Debian 12's source package) in the root"
  echo "deb-src $MIRROR bookworm main" > "$CHROOT/etc/apt/sources.list.d/bookworm-src.list"
  in_root "set -e; apt-get purge -y -qq libapriltag-dev libapriltag1 || true
    apt-get update -qq; mkdir -p /opt/apriltag; cd /opt/apriltag
    [ -d apriltag-3.3.0 ] || apt-get source -qq --only-source apriltag=3.3.0-1; cd apriltag-3.3.0
    sed -i /simple_demo/d CMakeLists.txt  # a Debian patch's demo needing FreeImage
    cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DBUILD_PYTHON_WRAPPER=OFF -DBUILD_EXAMPLES=OFF
    nice -n 10 cmake --build build -j$JOBS; cmake --install build; ldconfig" \
    > "$(dirname "$CHROOT")/apriltag.log" 2>&1 || apriltag_failed=1
  rm -f "$CHROOT/etc/apt/sources.list.d/bookworm-src.list"
  in_root "apt-get update -qq" >/dev/null 2>&1 || true
  if [ "${apriltag_failed:-0}" = 1 ]; then
    tail -20 "$(dirname "$CHROOT")/apriltag.log"; fail "building libapriltag in the root failed"
  fi
  rm -rf "$CHROOT/ws/build" "$CHROOT/ws/devel"  # CMake cached the former libapriltag
fi
in_root 'echo "portability_check: $(g++ --version | head -1); cmake $(cmake --version | head -1 | cut -d" " -f3); $(python3 --version); OpenCV $(pkg-config --modversion opencv4); Eigen $(pkg-config --modversion eigen3); yaml-cpp $(pkg-config --modversion yaml-cpp); apriltag $(pkg-config --modversion apriltag); Boost $(dpkg-query -W -f="\${Version}" libboost-dev 2>/dev/null)"'

# 3. The source (a copy: the root lives under build/, which a bind mount of
# the repository would show inside itself) and ../shared beside it.
rm -rf "$CHROOT/src/tag_amcl"
mkdir -p "$CHROOT/src/tag_amcl" "$CHROOT/ws/src"
tar -C "$ROOT" --exclude=./build --exclude=./.git -cf - . | tar -C "$CHROOT/src/tag_amcl" -xf -
ln -sfn /src/tag_amcl "$CHROOT/ws/src/tag_amcl"
if [ -d "$SHARED" ]; then
  mount_into "$CHROOT/src/shared" --bind "$SHARED"
  mount -o remount,bind,ro "$CHROOT/src/shared"
else
  echo "portability_check: no $SHARED: the tests that need it skip"
fi

echo "portability_check: catkin_make (Release, tests) in the root"
if ! in_root "cd /ws && nice -n 10 catkin_make -DCMAKE_BUILD_TYPE=Release -DCATKIN_ENABLE_TESTING=ON \
      -DPYTHON_EXECUTABLE=/usr/bin/python3 -j$JOBS all tests" > "$(dirname "$CHROOT")/build.log" 2>&1; then
  grep -E "error|Error|CMake Error" "$(dirname "$CHROOT")/build.log" | head -40
  tail -15 "$(dirname "$CHROOT")/build.log"
  fail "build failed in the bullseye root (log: $(dirname "$CHROOT")/build.log)"
fi
echo "portability_check: built ($(( $(date +%s) - START )) s so far)"

# 4. The unit tests: each test/unit gtest binary (and the fuzz corpus replay),
# then the Python tool tests. test_install_space.py is left out: it needs
# `catkin_make install`, a running roslaunch and rviz under Xvfb.
UNIT=$(cd "$ROOT" && find test/unit -name '*_test.cpp' -printf '%f\n' | sed 's/\.cpp$//' | sort)
cat > "$CHROOT/ws/run_unit_tests.sh" <<EOF
set +u
source /ws/devel/setup.bash
set -u
R=/ws/build/portability_results
rm -rf \$R; mkdir -p \$R
for t in $(echo $UNIT) fuzz_corpus_test; do
  bin=/ws/devel/lib/tag_amcl/\$t
  if [ ! -x "\$bin" ]; then
    echo "<testsuites><testsuite name='\$t' tests='1' failures='1'><testcase classname='\$t' name='binary'><failure message='not built'/></testcase></testsuite></testsuites>" > \$R/\$t.xml
    echo "\$t: not built"; continue
  fi
  (cd /ws/build && timeout 600 "\$bin" --gtest_output=xml:\$R/\$t.xml > \$R/\$t.log 2>&1)
  rc=\$?
  if [ \$rc -ne 0 ]; then
    echo "\$t: exit \$rc"; grep -E "^\[  FAILED  \]|Failure|error" \$R/\$t.log | head -10
    if [ ! -s \$R/\$t.xml ]; then
      echo "<testsuites><testsuite name='\$t' tests='1' failures='1'><testcase classname='\$t' name='binary'><failure message='exit \$rc without result'/></testcase></testsuite></testsuites>" > \$R/\$t.xml
    fi
  fi
done
cd /src/tag_amcl
TAG_AMCL_WS=/ws timeout 900 python3 -m pytest test/tools -q -p no:cacheprovider \
  --ignore=test/tools/test_install_space.py --junitxml=\$R/pytest-tools.xml 2>&1 | tail -15
python3 /src/tag_amcl/scripts/summarize_test_results.py \$R
EOF
echo "portability_check: running the unit tests in the root"
set +e
in_root "bash /ws/run_unit_tests.sh" 2>&1 | tee "$(dirname "$CHROOT")/tests.log" | grep -v '^[0-9]* passed, [0-9]* failed'
rc=${PIPESTATUS[0]}
set -e
summary=$(grep -E '^[0-9]+ passed, [0-9]+ failed' "$(dirname "$CHROOT")/tests.log" | tail -1)
elapsed
if [ -z "$summary" ]; then echo "0 passed, 1 failed"; exit 1; fi
echo "$summary"
exit "$rc"
