#!/usr/bin/env bash
# CPU of every node of bag_playback.launch on a simulated factory bag with the
# C920 at 30 fps (720p): what the whole system costs on the robot's computer.
#
# usage: tools/system_cpu.sh [SECONDS] [OUT_DIR]
#
# Writes a SECONDS (default 20) simulator bag of scenarios/factory.yaml
# (tag_amcl_sim_bag --no-omnicam --camera-rate 30), plays it through
# bag_playback.launch at rate 1 on its own ROS master, and prints per node:
# CPU seconds (utime + stime from /proc), the share of one core over the
# bag's duration (what it needs at real-time playback), per camera frame,
# and peak RSS; then the tag localizer's and tag_amcl's state lines (on this
# bag the filter is seeded and TRACKING within its first 0.1 s). Samples of
# every node's CPU over the run: OUT_DIR/samples.csv. Extra launch
# arguments: LAUNCH_ARGS (e.g. "tag_params:=my.yaml"). Exit 1 on a failed step.
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
WS="${TAG_AMCL_WS:-$ROOT/build/.ws}"
SECONDS_OF_BAG="${1:-20}"
OUT="${2:-$(mktemp -d /tmp/tag_amcl_system_cpu.XXXXXX)}"
mkdir -p "$OUT"
[ -f "$WS/devel/setup.bash" ] || { echo "system_cpu: no workspace at $WS (run scripts/build.sh)" >&2; exit 1; }
# shellcheck disable=SC1091
source "$WS/devel/setup.bash"
set -euo pipefail
BIN="$WS/devel/lib/tag_amcl"
BAG="$OUT/factory_30fps.bag"
"$BIN/tag_amcl_sim_bag" --scenario "$ROOT/scenarios/factory.yaml" --output "$BAG" --duration "$SECONDS_OF_BAG" \
  --no-omnicam --camera-rate 30 > "$OUT/sim_bag.log" 2>&1 || { echo "system_cpu: tag_amcl_sim_bag failed: $OUT/sim_bag.log" >&2; exit 1; }

port=$((21000 + RANDOM % 20000))
export ROS_MASTER_URI=http://127.0.0.1:$port ROS_HOME="$OUT/ros_home" ROS_LOG_DIR="$OUT/ros_home/log"
mkdir -p "$ROS_LOG_DIR"
roslaunch -p "$port" tag_amcl bag_playback.launch bag:="$BAG" map_file:="$ROOT/maps/factory.yaml" \
  tag_map:="$ROOT/config/tags/factory.yaml" ${LAUNCH_ARGS:-} > "$OUT/launch.log" 2>&1 &
launch=$!
trap 'kill $launch 2>/dev/null || true' EXIT
# The player is required: roslaunch ends when the bag has played. Sample each
# node's /proc just before that, while they still run.
node_pids() { pgrep -P "$launch" -f "$1" || true; }
status_line=""
deadline=$((SECONDS + SECONDS_OF_BAG + 60))
declare -A cpu rss
echo "wall_s,node,cpu_s" > "$OUT/samples.csv"
ticks=$(getconf CLK_TCK)
while kill -0 "$launch" 2>/dev/null && [ $SECONDS -lt $deadline ]; do
  now=$(date +%s.%N)
  for node in tag_localizer_node tag_amcl_node tag_amcl_play_bag; do
    for pid in $(node_pids "$node"); do
      [ -r "/proc/$pid/stat" ] || continue
      cpu[$node]=$(awk -v t="$ticks" '{printf "%.2f", ($14 + $15) / t}' "/proc/$pid/stat" 2>/dev/null || echo "${cpu[$node]:-?}")
      rss[$node]=$(awk '/VmHWM/{print $2}' "/proc/$pid/status" 2>/dev/null || echo "${rss[$node]:-?}")
      echo "$now,$node,${cpu[$node]}" >> "$OUT/samples.csv"
    done
  done
  sleep 0.2
done
# CPU per second of bag (start-up included): the share of a core the node
# needs when the bag plays in real time. This machine plays the bag (1.6 GB
# of raw 720p frames for 20 s) slower than real time, so the wall-clock share
# would flatter every node; the frames and scans are the same either way.
frames=$((SECONDS_OF_BAG * 30))
for node in tag_localizer_node tag_amcl_node tag_amcl_play_bag; do
  c=${cpu[$node]:-?}
  share=$(awk -v c="$c" -v s="$SECONDS_OF_BAG" 'BEGIN{ if (c == "?") print "?"; else printf "%.1f", 100 * c / s }')
  per_frame=$(awk -v c="$c" -v f="$frames" 'BEGIN{ if (c == "?") print "?"; else printf "%.2f", 1000 * c / f }')
  echo "$node cpu_s $c percent_of_a_core_per_bag_second $share ms_per_camera_frame $per_frame peak_rss_kib ${rss[$node]:-?}"
done
grep -E "tag_amcl: .*(TRACKING|seeded)|tag_localizer: (every frame|the filter tracks|idle)" "$OUT/launch.log" | tail -6 || true
echo "outputs in $OUT"
