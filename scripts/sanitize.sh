#!/usr/bin/env bash
# Sanitizer builds of tag_amcl, each in its own catkin workspace (never the
# normal build/.ws), RelWithDebInfo so that reports carry file:line.
#
#   scripts/sanitize.sh [address]   AddressSanitizer + UndefinedBehaviorSanitizer
#                                   (build/.ws_asan): every gtest binary and the
#                                   rostests interface, bad_input, intel_bag,
#                                   tag_seeding, kidnap, landmark_plugin.
#   scripts/sanitize.sh thread      ThreadSanitizer (build/.ws_tsan): the
#                                   multi-threaded programs on a short simulated
#                                   bag (scripts/tsan_run.sh).
#
# Every sanitizer report goes to a file under <ws>/sanitizer_logs (log_path),
# so that reports of nodes started by rostest or by a test script are kept.
# Exits non-zero, with a closing line "sanitize: ...", when a test fails or
# any report was written. TAG_AMCL_WS=/dir moves the workspace; SANITIZE_SKIP_BUILD=1
# reuses a built one; SANITIZE_GTEST_FILTER=regex runs only matching gtest
# binaries (all by default); SANITIZE_ROSTESTS="a b" overrides the rostest list;
# SANITIZE_BUILD_ONLY=1 only builds.
# The body is one block, read whole before it runs: editing the file during
# a run does not change that run.
{
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
set -o pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
MODE="${1:-address}"
case "$MODE" in
  address)
    WS="${TAG_AMCL_WS:-$ROOT/build/.ws_asan}"
    # -fno-sanitize-recover: the first undefined behaviour ends the program
    # (halt on error) instead of printing and continuing.
    SAN_FLAGS="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all"
    TARGETS="all tests"
    ;;
  thread)
    WS="${TAG_AMCL_WS:-$ROOT/build/.ws_tsan}"
    SAN_FLAGS="-fsanitize=thread -fno-omit-frame-pointer"
    # Only the programs of the run (the gtests are single-threaded).
    TARGETS="tag_amcl_node tag_localizer_node tag_amcl_plugins tag_amcl_sim_bag localization_panel_probe"
    ;;
  *) echo "usage: $0 [address|thread]"; exit 2 ;;
esac
SUPP="$ROOT/test/sanitizers"
LOGS="$WS/sanitizer_logs"
RESULTS="$WS/build/test_results_sanitize"
START=$(date +%s)

# --- build ---------------------------------------------------------------------
if [ "${SANITIZE_SKIP_BUILD:-0}" != 1 ]; then
  "$ROOT/scripts/link_package.sh" "$WS"
  ( cd "$WS" && nice -n 10 catkin_make -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DPYTHON_EXECUTABLE=/usr/bin/python3 -DCATKIN_ENABLE_TESTING=ON \
      "-DCMAKE_C_FLAGS=$SAN_FLAGS" "-DCMAKE_CXX_FLAGS=$SAN_FLAGS" \
      "-DCMAKE_EXE_LINKER_FLAGS=$SAN_FLAGS" "-DCMAKE_SHARED_LINKER_FLAGS=$SAN_FLAGS" \
      "-DCMAKE_MODULE_LINKER_FLAGS=$SAN_FLAGS" \
      -j2 $TARGETS ) > "$WS.build.log" 2>&1
  build_rc=$?
  grep -E "error:|Error [0-9]" "$WS.build.log" | head -20
  if [ $build_rc -ne 0 ]; then
    echo "sanitize: build failed (see $WS.build.log)"
    exit 1
  fi
fi
if [ ! -f "$WS/devel/setup.bash" ]; then echo "sanitize: no workspace at $WS"; exit 1; fi
if [ "${SANITIZE_BUILD_ONLY:-0}" = 1 ]; then echo "sanitize ($MODE): built in $WS"; exit 0; fi

rm -rf "$LOGS" "$RESULTS"
mkdir -p "$LOGS" "$RESULTS/tag_amcl"
# Options for every instrumented process started from here (Python ignores them).
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:log_path=$LOGS/san:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:log_path=$LOGS/san:suppressions=$SUPP/ubsan.supp"
export LSAN_OPTIONS="suppressions=$SUPP/lsan.supp:print_suppressions=0"
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:log_path=$LOGS/san:suppressions=$SUPP/tsan.supp"

set +u
# shellcheck disable=SC1091
source "$WS/devel/setup.bash"

if [ "$MODE" = thread ]; then
  "$ROOT/scripts/tsan_run.sh" "$WS" "$RESULTS"
  rc=$?
else
  # --- gtests: every unit-test binary the build made ---------------------------
  n_bin=0; crashed=()
  for t in "$WS"/devel/lib/tag_amcl/*_test; do
    name=$(basename "$t")
    if [ -n "${SANITIZE_GTEST_FILTER:-}" ] && ! [[ "$name" =~ $SANITIZE_GTEST_FILTER ]]; then continue; fi
    n_bin=$((n_bin + 1))
    t0=$(date +%s)
    ( cd "$WS/build" && timeout 1800 nice -n 10 "$t" --gtest_output="xml:$RESULTS/tag_amcl/gtest-$name.xml" \
        > "$RESULTS/$name.log" 2>&1 )
    code=$?
    echo "gtest $name: exit $code, $(( $(date +%s) - t0 )) s"
    if [ $code -ne 0 ] && ! grep -q "<failure" "$RESULTS/tag_amcl/gtest-$name.xml" 2>/dev/null; then
      # Died (sanitizer, signal, timeout) before writing a failure: count it.
      crashed+=("$name")
      cat > "$RESULTS/tag_amcl/gtest-$name-crash.xml" <<XML
<testsuite name="$name" tests="1" failures="1"><testcase classname="$name" name="binary_exit_$code"><failure message="exit $code, see $RESULTS/$name.log"/></testcase></testsuite>
XML
    fi
  done
  # --- rostests ---------------------------------------------------------------
  ROSTESTS="${SANITIZE_ROSTESTS:-interface bad_input intel_bag tag_seeding kidnap landmark_plugin}"
  for r in $ROSTESTS; do
    t0=$(date +%s)
    nice -n 10 rostest --results-base-dir="$RESULTS" tag_amcl "$r.test" > "$RESULTS/rostest-$r.log" 2>&1
    code=$?
    echo "rostest $r: exit $code, $(( $(date +%s) - t0 )) s"
    if [ $code -ne 0 ] && ! ls "$RESULTS"/tag_amcl/rostest-*"$r"*.xml > /dev/null 2>&1; then
      cat > "$RESULTS/tag_amcl/rostest-$r-crash.xml" <<XML
<testsuite name="$r" tests="1" failures="1"><testcase classname="$r" name="rostest_exit_$code"><failure message="exit $code"/></testcase></testsuite>
XML
    fi
  done
  /usr/bin/python3 "$ROOT/scripts/summarize_test_results.py" "$RESULTS"
  rc=$?
  echo "sanitize: $n_bin gtest binaries, rostests: $ROSTESTS"
fi

# --- sanitizer reports ---------------------------------------------------------
reports=$(find "$LOGS" -type f -size +0 | sort)
n_reports=$(echo -n "$reports" | grep -c . || true)
for f in $reports; do
  echo "===== $f"
  head -60 "$f"
done
secs=$(( $(date +%s) - START ))
if [ "$n_reports" -ne 0 ] || [ $rc -ne 0 ]; then
  echo "sanitize ($MODE): FAILED, $n_reports sanitizer report(s), tests exit $rc, $secs s"
  exit 1
fi
echo "sanitize ($MODE): OK, 0 sanitizer reports, all tests passed, $secs s"
exit 0
}
