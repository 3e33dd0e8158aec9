#!/usr/bin/env bash
# The main job on its embedded default: the whole system (simulated Robotino
# -> tag localizer -> particle filter with the kidnap monitor) on the factory
# world with a kidnap in the middle, headless and faster than real time
# (tag_amcl_sim_run, no ROS master). Prints the table (first fix, error while
# tracking, particles, kidnap detection and recovery) and writes the figures
# to build/demo/.
#   DEMO_SCENARIO=name   another scenario (scenarios/NAME.yaml)
#   rviz=1               with DISPLAY set: afterwards, the same scenario live in
#                        rviz (roslaunch tag_amcl demo.launch rviz:=true)
#   DEMO_INTEL=1         also localize on the real Intel Research Lab log
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
set -eo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
WS="${TAG_AMCL_WS:-$ROOT/build/.ws}"
OUT="$ROOT/build/demo"
SCENARIO="${DEMO_SCENARIO:-factory_kidnap}"

/usr/bin/python3 "$ROOT/tools/demo_report.py" --scenario "$SCENARIO" --output-dir "$OUT" \
  --program "$WS/devel/lib/tag_amcl/tag_amcl_sim_run"

if [ "${DEMO_INTEL:-0}" = 1 ]; then
  CASE="${TAG_AMCL_DATA:-$ROOT/../shared/data}/benchmark2d/intel"
  if [ -f "$CASE/case.yaml" ]; then
    echo "demo: localizing on the Intel Research Lab log (params: benchmark2d/params_diff.yaml)"
    /usr/bin/python3 "$ROOT/tools/localize_case.py" "$CASE" --output-dir "$OUT/intel"
  else
    echo "demo: the Intel Research Lab case is not at $CASE (../shared/data/benchmark2d/intel); skipped"
  fi
fi

if [ "${rviz:-0}" = 1 ]; then
  if [ -z "${DISPLAY:-}" ]; then
    echo "demo: rviz=1 needs a display (DISPLAY is not set); skipped"
    exit 0
  fi
  # The scenario's world (factory_kidnap runs in factory): its map and tag map.
  WORLD="$(basename "$(grep -m1 -E '^\s*map:' "$ROOT/scenarios/$SCENARIO.yaml" | awk '{print $2}')" .yaml)"
  echo "demo: the same scenario live in rviz (Ctrl-C to stop)"
  # shellcheck disable=SC1091
  source "$WS/devel/setup.bash"
  exec roslaunch tag_amcl demo.launch scenario:="$SCENARIO" world:="$WORLD" rviz:=true
fi
