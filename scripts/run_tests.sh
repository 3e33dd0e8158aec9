#!/usr/bin/env bash
# Builds tag_amcl with its tests and runs all of them: gtest unit tests,
# rostests (each with its own ROS master) and the Python tool tests. Prints
# one closing line "N passed, N failed" computed from the JUnit result files,
# and exits non-zero on any failure, on a build error, or when no test ran.
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
set -o pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
WS="${TAG_AMCL_WS:-$ROOT/build/.ws}"
RESULTS="$WS/build/test_results"

if ! "$ROOT/scripts/build.sh" all tests; then
  echo "build failed"
  echo "0 passed, 1 failed"
  exit 1
fi
# The install space, which test/tools/test_install_space.py runs from (seconds: nothing is compiled again).
if ! "$ROOT/scripts/build.sh" install > "$WS/install.log" 2>&1; then
  tail -20 "$WS/install.log"
  echo "install failed"
  echo "0 passed, 1 failed"
  exit 1
fi

rm -rf "$RESULTS"
mkdir -p "$RESULTS/tag_amcl"
cd "$WS"
# run_tests exits 0 even when tests fail; the XML files are the truth.
catkin_make -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3 run_tests -j1 \
  2>&1 | tee "$WS/run_tests.log" | grep -E "^\[ *(RUN|OK|FAILED|PASSED) |^\[ROSTEST\]|SUMMARY|^ \* RESULT|FAILURE|Error" || true

cd "$ROOT"
TAG_AMCL_WS="$WS" /usr/bin/python3 -m pytest test/tools -q --junitxml="$RESULTS/tag_amcl/pytest-tools.xml" || true

exec /usr/bin/python3 "$ROOT/scripts/summarize_test_results.py" "$RESULTS"
