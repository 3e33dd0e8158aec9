#!/usr/bin/env bash
# Runs filter_bench from a workspace built by scripts/build.sh (builds
# nothing) and keeps its output in build/benchmarks/filter_bench.txt.
# Usage: benchmarks/run_benchmarks.sh [filter_bench arguments, e.g. --quick]
#   TAG_AMCL_WS=/some/dir      workspace of the binary (default build/.ws)
#   TAG_AMCL_BENCH_OUT=file    where to keep the output
set -eo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
WS="${TAG_AMCL_WS:-$ROOT/build/.ws}"
BIN="$WS/devel/lib/tag_amcl/filter_bench"
if [ ! -x "$BIN" ]; then
  echo "run_benchmarks.sh: $BIN not found; build it first:" >&2
  echo "  TAG_AMCL_WS=$WS bash scripts/build.sh" >&2
  exit 1
fi
OUT="${TAG_AMCL_BENCH_OUT:-$ROOT/build/benchmarks/filter_bench.txt}"
mkdir -p "$(dirname "$OUT")"
# OpenCV links OpenBLAS, whose worker threads spin at start-up; the benchmark
# is single-threaded, so keep them out of the way.
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
cd "$ROOT"
{
  echo "# $(date '+%Y-%m-%d %H:%M:%S %Z') $BIN $*"
  "$BIN" "$@"
} 2>&1 | tee "$OUT"
