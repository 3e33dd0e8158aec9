#!/usr/bin/env bash
# Builds the libFuzzer harnesses (test/fuzz, clang with ASan + UBSan, into
# build/fuzz) and runs each for SECONDS, one at a time, under nice:
#
#   tools/fuzz_all.sh 600              every harness 10 minutes
#   tools/fuzz_all.sh 60 fuzz_image    one harness (any number of names)
#   tools/fuzz_all.sh --replay         (or 0) replay the committed corpora only (CI: seconds)
#
# Each run starts from test/fuzz/corpus/<harness>/ and writes what it finds
# new to build/fuzz/new_corpus/<harness>/ (never into the repository); a
# crash, a hang over 1 s (-timeout=1) or an allocation over the RSS limit is
# saved in build/fuzz/crashes/ and makes the script exit 1. Inputs are at
# most 1 MiB. The closing table gives executions and seconds per harness.
# Environment: FUZZ_JOBS (make -j, default 2), FUZZ_RSS_MB (default 2048).
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
set -uo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
BUILD="$ROOT/build/fuzz"
JOBS="${FUZZ_JOBS:-2}"
RSS_MB="${FUZZ_RSS_MB:-2048}"
HARNESSES=(fuzz_map_yaml fuzz_tag_map fuzz_scenario fuzz_feature_map fuzz_camera_calibration
           fuzz_camera_info fuzz_offline_params fuzz_laser_scan fuzz_image fuzz_compressed_image fuzz_bag)

if [ $# -lt 1 ]; then
  sed -n '2,14p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
SECS="$1"
shift
if [ "$SECS" = "--replay" ]; then SECS=0; fi
if ! [[ "$SECS" =~ ^[0-9]+$ ]]; then
  echo "fuzz_all: SECONDS must be a whole number or --replay, got '$SECS'" >&2
  exit 2
fi
if [ $# -gt 0 ]; then HARNESSES=("$@"); fi

mkdir -p "$BUILD"
if ! command -v clang++ >/dev/null; then
  echo "fuzz_all: clang++ missing: scripts/install_deps.sh installs clang and libfuzzer-14-dev" >&2
  exit 1
fi
if [ ! -f "$BUILD/CMakeCache.txt" ]; then
  (cd "$BUILD" && CXX=clang++ nice -n 10 cmake "$ROOT/test/fuzz" -DCMAKE_BUILD_TYPE= >"$BUILD/cmake.log" 2>&1) ||
    { tail -20 "$BUILD/cmake.log"; exit 1; }
fi
if ! nice -n 10 make -C "$BUILD" -j"$JOBS" "${HARNESSES[@]}" fuzz_corpus_test >"$BUILD/make.log" 2>&1; then
  grep -E "error|Error" "$BUILD/make.log" | head -20
  echo "fuzz_all: build failed, see $BUILD/make.log" >&2
  exit 1
fi

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"

if [ "$SECS" -eq 0 ]; then
  # Every committed input through every harness under the sanitizers.
  filter=""
  if [ $# -gt 0 ]; then filter="--gtest_filter=$(printf 'Harnesses/CorpusReplay.EveryInputRunsThrough/%s:' "${HARNESSES[@]}")"; fi
  start=$(date +%s.%N)
  nice -n 10 "$BUILD/fuzz_corpus_test" $filter --gtest_output="xml:$BUILD/replay.xml" 2>&1 | tail -3
  rc=${PIPESTATUS[0]}
  printf "fuzz_all: replay of %s corpus inputs took %.1f s, exit %d\n" \
    "$(find "$ROOT/test/fuzz/corpus" -type f | wc -l)" "$(awk -v s="$start" -v e="$(date +%s.%N)" 'BEGIN { print e - s }')" "$rc"
  exit "$rc"
fi

mkdir -p "$BUILD/crashes"
failed=0
summary=()
for h in "${HARNESSES[@]}"; do
  corpus="$ROOT/test/fuzz/corpus/$h"
  scratch="$BUILD/new_corpus/$h"
  mkdir -p "$scratch"
  log="$BUILD/$h.log"
  echo "fuzz_all: $h for $SECS s (log $log)"
  # -rss_limit_mb also caps single allocations (-malloc_limit_mb defaults to it).
  nice -n 10 "$BUILD/$h" "$scratch" "$corpus" -max_total_time="$SECS" -timeout=1 -rss_limit_mb="$RSS_MB" \
    -max_len=1048576 -artifact_prefix="$BUILD/crashes/$h-" -print_final_stats=1 -reload=0 >"$log" 2>&1
  rc=$?
  execs=$(grep -E "^stat::number_of_executed_units" "$log" | awk '{print $2}')
  secs=$(grep -E "^stat::[a-z_]*time|Done [0-9]+ runs in" "$log" | grep -oE "in [0-9]+ second" | grep -oE "[0-9]+" | tail -1)
  status=ok
  if [ "$rc" -ne 0 ]; then
    status="FINDING (exit $rc): $(grep -E "^==[0-9]+==ERROR|SUMMARY|ALARM|out-of-memory|deadly signal" "$log" | head -2 | tr '\n' ' ')"
    failed=1
  fi
  summary+=("$(printf "%-26s %12s execs %6s s  %s" "$h" "${execs:-?}" "${secs:-?}" "$status")")
done
echo
printf "%s\n" "${summary[@]}"
echo "crashes: $BUILD/crashes ($(find "$BUILD/crashes" -type f | wc -l) files); new inputs: $BUILD/new_corpus"
exit "$failed"
