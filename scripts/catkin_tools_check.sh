#!/usr/bin/env bash
# catkin_tools check (issue 15, item 4): `catkin build` with an install space
# in a fresh workspace (CATKIN_TOOLS_CHECK_DIR, default build/catkin_tools),
# as a lab builds a Noetic robot's workspace, then the install-space test
# (test/tools/test_install_space.py: every program, library, launch, config
# and plugin description installed, the test plugin not, demo.launch run from
# install/setup.bash alone with the landmark plugin and the rviz panel).
# Testing is off (CATKIN_ENABLE_TESTING=OFF), as in a production build: the
# package must build and install without its tests.
# Prints the elapsed time and a last line "N passed, N failed"; exits
# non-zero on a failure. Long (a full Release build): not part of `make test`.
set -euo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
OUT="${CATKIN_TOOLS_CHECK_DIR:-$ROOT/build/catkin_tools}"
WS="$OUT/ws"
START=$(date +%s)
fail() {
  echo "catkin_tools_check: $*"
  echo "catkin_tools_check: elapsed $(( $(date +%s) - START )) s"
  echo "0 passed, 1 failed"
  exit 1
}
command -v catkin >/dev/null || fail "no catkin command: scripts/install_deps.sh installs catkin-tools"

rm -rf "$WS"
"$ROOT/scripts/link_package.sh" "$WS"
cd "$WS"
catkin init > /dev/null
catkin config --install --cmake-args -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3 \
  -DCATKIN_ENABLE_TESTING=OFF > /dev/null
echo "catkin_tools_check: $(catkin --version | head -1); catkin build (install space, Release, no tests)"
nice -n 10 catkin build --no-status --no-notify -j2 > "$OUT/build.log" 2>&1 \
  || { tail -30 "$OUT/build.log"; fail "catkin build failed (log: $OUT/build.log)"; }
echo "catkin_tools_check: built ($(( $(date +%s) - START )) s so far); the install-space test"
RESULTS="$OUT/results"
rm -rf "$RESULTS"
mkdir -p "$RESULTS"
set +e
(cd "$ROOT" && TAG_AMCL_WS="$WS" timeout 600 /usr/bin/python3 -m pytest test/tools/test_install_space.py -q \
  -p no:cacheprovider --junitxml="$RESULTS/install_space.xml" 2>&1 | tail -8)
set -e
echo "catkin_tools_check: elapsed $(( $(date +%s) - START )) s"
/usr/bin/python3 "$ROOT/scripts/summarize_test_results.py" "$RESULTS"
