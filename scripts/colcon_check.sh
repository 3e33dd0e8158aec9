#!/usr/bin/env bash
# colcon check (issue 15, item 5): `colcon build` and `colcon test` of tag_amcl
# in a fresh workspace, with colcon from PyPI (colcon-common-extensions) in a
# virtual environment of its own (COLCON_CHECK_DIR/venv, kept between runs).
#
#   COLCON_CHECK_DIR (default build/colcon): venv/ and ws/ (made anew each run;
#   ws/src/tag_amcl links the repository's entries as scripts/build.sh does).
#
# colcon builds the package in isolation (ros.catkin: build/tag_amcl,
# install/tag_amcl); colcon-ros builds catkin's `tests` target (the gtest
# binaries, which catkin leaves out of `all`) after `all` by itself (unless
# --catkin-skip-building-tests), so one `colcon build` serves. `colcon test` runs the
# unit tests only (`--ctest-args -R _gtest_`: catkin's ctest names for
# catkin_add_gtest, i.e. test/unit and the fuzz corpus replay); the rostests
# are `make test`'s. Prints the elapsed time and a last line "N passed,
# N failed" from the JUnit files; exits non-zero on a failure. Long (a full
# Release build): not part of `make test`.
set -euo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
OUT="${COLCON_CHECK_DIR:-$ROOT/build/colcon}"
VENV="$OUT/venv"
WS="$OUT/ws"
START=$(date +%s)
fail() {
  echo "colcon_check: $*"
  echo "colcon_check: elapsed $(( $(date +%s) - START )) s"
  echo "0 passed, 1 failed"
  exit 1
}

if [ ! -x "$VENV/bin/colcon" ]; then
  echo "colcon_check: colcon-common-extensions from PyPI into $VENV"
  rm -rf "$VENV"
  /usr/bin/python3 -m venv "$VENV"
  "$VENV/bin/pip" install -q --upgrade pip > /dev/null
  "$VENV/bin/pip" install -q colcon-common-extensions || fail "pip install colcon-common-extensions failed"
fi
echo "colcon_check: $("$VENV/bin/pip" list 2>/dev/null | grep -E '^colcon-(core|ros|cmake) ' | tr -s ' ' | paste -sd, -)"

rm -rf "$WS"
"$ROOT/scripts/link_package.sh" "$WS"
cd "$WS"
ARGS=(--event-handlers console_cohesion- --cmake-args -DCMAKE_BUILD_TYPE=Release
      -DPYTHON_EXECUTABLE=/usr/bin/python3 -DCATKIN_ENABLE_TESTING=ON)
export MAKEFLAGS=-j2
echo "colcon_check: colcon build"
nice -n 10 "$VENV/bin/colcon" build "${ARGS[@]}" > "$OUT/build.log" 2>&1 \
  || { tail -30 "$OUT/build.log"; fail "colcon build failed (log: $OUT/build.log)"; }
echo "colcon_check: built ($(( $(date +%s) - START )) s so far); colcon test --ctest-args -R _gtest_"
set +e
nice -n 10 "$VENV/bin/colcon" test --return-code-on-test-failure --event-handlers console_cohesion- \
  --ctest-args -R _gtest_ > "$OUT/test.log" 2>&1
rc=$?
set -e
tail -5 "$OUT/test.log"
"$VENV/bin/colcon" test-result --test-result-base build | tail -3
echo "colcon_check: elapsed $(( $(date +%s) - START )) s"
set +e
/usr/bin/python3 "$ROOT/scripts/summarize_test_results.py" build/tag_amcl/test_results
sum_rc=$?
set -e
if [ "$rc" -ne 0 ] || [ "$sum_rc" -ne 0 ]; then exit 1; fi
