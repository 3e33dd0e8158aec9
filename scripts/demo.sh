#!/usr/bin/env bash
# The main job on its embedded default: localize the robot on the real Intel
# Research Lab log (../shared/data/benchmark2d/intel) with tag_amcl_offline,
# print a summary and write the map with the estimated trajectory as a PNG.
# Without the data it says where to get it and exits 0.
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
set -eo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
DATA="${TAG_AMCL_DATA:-$ROOT/../shared/data}"
CASE="$DATA/benchmark2d/intel"
OUT="$ROOT/build/demo"

if [ ! -f "$CASE/case.yaml" ]; then
  echo "demo: the Intel Research Lab case is not at $CASE."
  echo "demo: it comes with the project's shared data (../shared/data/benchmark2d/intel, from"
  echo "demo: the SLAM benchmark of Kümmerle et al. 2009); put it there or set TAG_AMCL_DATA."
  exit 0
fi
echo "demo: localizing on the Intel Research Lab log (params: benchmark2d/params_diff.yaml)"
/usr/bin/python3 "$ROOT/tools/localize_case.py" "$CASE" --output-dir "$OUT"
