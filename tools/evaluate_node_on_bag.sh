#!/usr/bin/env bash
# Runs tag_amcl_node on a benchmark case the way a user runs ROS amcl on a
# bag, and scores it.
#
# usage: tools/evaluate_node_on_bag.sh CASE_DIR PARAMS.yaml [RATE]
#
#   CASE_DIR     a benchmark case folder (case.yaml, map.yaml, the bag, the
#                .relations), e.g. ../shared/data/benchmark2d/intel
#   PARAMS.yaml  node parameters (amcl names), e.g. .../benchmark2d/params_diff.yaml
#   RATE         rosbag play rate (default 10)
#
# What it does: starts its own roscore on a free port (ROS_MASTER_URI), sets
# use_sim_time, loads PARAMS.yaml as tag_amcl_node's private parameters plus
# map_file:=CASE_DIR/map.yaml and initial_pose_x/y/a from case.yaml, starts
# the node and tools/record_trajectory.py (map -> base_link at every scan),
# plays the whole bag with `rosbag play --clock -r RATE`, waits for the
# recorder to catch up, reads the node's CPU time (utime + stime from
# /proc/PID/stat) and peak RSS (VmHWM from /proc/PID/status) while it still
# runs, stops everything it started by PID, and prints the relations error
# (tools/relations_error.py --max-dt 0.0005), the CPU seconds and peak RSS.
# Two trajectories are scored: tf's map -> base_link at each scan stamp (the
# headline figure: what any tf consumer sees) and the node's own estimate
# per scan (see tools/record_trajectory.py: with map -> odom also sent at the
# scan's stamp the two agree; a localizer that only post-dates it, as amcl,
# makes the first lag one correction behind).
#
# The workspace is TAG_AMCL_WS (default build/.ws of the repository); build
# it first (scripts/build.sh). Outputs (trajectory.csv, node and tool logs,
# result.txt) stay in OUT_DIR (default a new /tmp/tag_amcl_eval.XXXXXX).
# PLAY_ARGS adds rosbag play options (e.g. PLAY_ARGS="-u 120" for a quick
# look at the first 120 s; the score then covers those relations only).
# Exit status: 0 scored, 1 a step failed, 2 bad usage.
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
WS="${TAG_AMCL_WS:-$ROOT/build/.ws}"
PY=/usr/bin/python3

usage() { sed -n '5,12p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
[ $# -ge 2 ] && [ $# -le 3 ] || usage
[ -d "$1" ] || { echo "evaluate_node_on_bag: $1: no such case directory" >&2; exit 2; }
[ -f "$2" ] || { echo "evaluate_node_on_bag: $2: no such parameter file" >&2; exit 2; }
[ -f "$WS/devel/setup.bash" ] || {
  echo "evaluate_node_on_bag: no workspace at $WS (run scripts/build.sh or set TAG_AMCL_WS)" >&2; exit 1; }
# shellcheck disable=SC1091
source "$WS/devel/setup.bash"  # before set -u: the profile scripts read unset variables
set -euo pipefail

CASE_DIR="$(cd "$1" && pwd)"
PARAMS="$(cd "$(dirname "$2")" && pwd)/$(basename "$2")"
RATE="${3:-10}"
OUT_DIR="${OUT_DIR:-$(mktemp -d /tmp/tag_amcl_eval.XXXXXX)}"
mkdir -p "$OUT_DIR"
log() { echo "[evaluate_node_on_bag] $*" >&2; }

# The case: bag, relations, map, start pose, number of scans.
eval "$("$PY" - "$CASE_DIR/case.yaml" "$PARAMS" <<'EOF'
import shlex, sys, yaml
with open(sys.argv[1]) as f:
    case = yaml.safe_load(f)
x, y, a = (float(v) for v in case["initial_pose"])
values = {"BAG": case["bag"], "RELATIONS": case["relations"], "MAP": case.get("map", "map.yaml"),
          "POSE_X": repr(x), "POSE_Y": repr(y), "POSE_A": repr(a),
          "N_SCANS": str(int(case.get("n_scans", 0))), "CASE_NAME": case.get("name", "case")}
for key, value in values.items():
    print("%s=%s" % (key, shlex.quote(str(value))))
with open(sys.argv[2]) as f:
    params = yaml.safe_load(f) or {}
print("TOLERANCE=%s" % shlex.quote(repr(float(params.get("transform_tolerance", 0.1)))))
EOF
)"
for f in "$CASE_DIR/$BAG" "$CASE_DIR/$RELATIONS" "$CASE_DIR/$MAP"; do
  [ -f "$f" ] || { log "missing $f"; exit 1; }
done
NODE_BIN="$(catkin_find --first-only --libexec tag_amcl tag_amcl_node 2>/dev/null || true)"
[ -x "$NODE_BIN" ] || { log "tag_amcl_node not built in $WS"; exit 1; }

# Own master on a free port, own log directory.
PORT="$("$PY" -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')"
export ROS_MASTER_URI="http://127.0.0.1:$PORT"
export ROS_IP=127.0.0.1
unset ROS_HOSTNAME
export ROS_HOME="$OUT_DIR/ros_home"
export ROS_LOG_DIR="$OUT_DIR/ros_log"

PIDS=()  # everything started here, in start order
stop_pid() {  # SIGINT, then SIGTERM, then SIGKILL; only our own PIDs
  local pid=$1 waited=0
  kill -0 "$pid" 2>/dev/null || return 0
  kill -INT "$pid" 2>/dev/null || true
  while kill -0 "$pid" 2>/dev/null; do
    sleep 0.1; waited=$((waited + 1))
    if [ $waited -eq 100 ]; then kill -TERM "$pid" 2>/dev/null || true; fi
    if [ $waited -eq 150 ]; then kill -KILL "$pid" 2>/dev/null || true; fi
  done
  wait "$pid" 2>/dev/null || true
}
cleanup() {
  local i
  for ((i = ${#PIDS[@]} - 1; i >= 0; i--)); do stop_pid "${PIDS[$i]}"; done
  PIDS=()
}
trap cleanup EXIT
trap 'exit 1' INT TERM

# Waits (bounded) for a ROS graph condition; see the cases below.
graph_wait() {
  "$PY" - "$@" <<'EOF'
import sys, time
import rosgraph
what, timeout = sys.argv[1], float(sys.argv[2])
args = sys.argv[3:]
master = rosgraph.Master("/evaluate_node_on_bag")
deadline = time.monotonic() + timeout
while time.monotonic() < deadline:
    try:
        if what == "master":
            master.getPid()
            sys.exit(0)
        publishers, subscribers, _ = master.getSystemState()
        subs = {topic: nodes for topic, nodes in subscribers}
        pubs = {topic: nodes for topic, nodes in publishers}
        if what == "subscribed":  # node topic...: node subscribes to every topic
            node, topics = args[0], args[1:]
            if all(node in subs.get(t, []) for t in topics):
                sys.exit(0)
        elif what == "published":
            node, topics = args[0], args[1:]
            if all(node in pubs.get(t, []) for t in topics):
                sys.exit(0)
    except Exception:
        pass
    time.sleep(0.1)
sys.exit(1)
EOF
}

log "case $CASE_NAME: $CASE_DIR/$BAG at -r $RATE; params $PARAMS; outputs in $OUT_DIR"
roscore -p "$PORT" >"$OUT_DIR/roscore.log" 2>&1 &
PIDS+=($!)
graph_wait master 30 || { log "roscore did not come up (see $OUT_DIR/roscore.log)"; exit 1; }

rosparam set /use_sim_time true
rosparam load "$PARAMS" /tag_amcl
rosparam set /tag_amcl/map_file "$CASE_DIR/$MAP"
rosparam set /tag_amcl/initial_pose_x "$POSE_X"
rosparam set /tag_amcl/initial_pose_y "$POSE_Y"
rosparam set /tag_amcl/initial_pose_a "$POSE_A"

"$NODE_BIN" __name:=tag_amcl >"$OUT_DIR/node.log" 2>&1 &
NODE_PID=$!
PIDS+=("$NODE_PID")
"$PY" "$ROOT/tools/record_trajectory.py" __name:=trajectory_recorder \
  _output:="$OUT_DIR/trajectory.csv" _estimate_output:="$OUT_DIR/trajectory_estimate.csv" \
  _transform_tolerance:="$TOLERANCE" >"$OUT_DIR/recorder.log" 2>&1 &
RECORDER_PID=$!
PIDS+=("$RECORDER_PID")
graph_wait subscribed 60 /tag_amcl /scan /tf || {
  log "tag_amcl_node did not come up:"; tail -5 "$OUT_DIR/node.log" >&2; exit 1; }
graph_wait published 60 /tag_amcl /tag_amcl/status || {
  log "tag_amcl_node did not finish starting:"; tail -5 "$OUT_DIR/node.log" >&2; exit 1; }
graph_wait subscribed 60 /trajectory_recorder /scan /tf || {
  log "record_trajectory did not come up:"; tail -5 "$OUT_DIR/recorder.log" >&2; exit 1; }

# The node's own counters (scans processed, filter updates) from /diagnostics.
"$PY" - "$OUT_DIR/node_counters.txt" >"$OUT_DIR/diagnostics_watch.log" 2>&1 <<'EOF' &
import sys
import rospy
from diagnostic_msgs.msg import DiagnosticArray
path = sys.argv[1]
def received(msg):
    for status in msg.status:
        if status.name.endswith("Localization"):
            values = {kv.key: kv.value for kv in status.values}
            with open(path, "w") as f:
                f.write("%s %s\n" % (values.get("scans processed", "?"), values.get("filter updates", "?")))
rospy.init_node("diagnostics_watch")
rospy.Subscriber("/diagnostics", DiagnosticArray, received, queue_size=10)
rospy.spin()
EOF
WATCH_PID=$!
PIDS+=("$WATCH_PID")
graph_wait subscribed 60 /diagnostics_watch /diagnostics || { log "diagnostics watch did not come up"; exit 1; }

# -d 1: one second after advertising, for the subscribers to connect.
START=$(date +%s.%N)
# shellcheck disable=SC2086
rosbag play --clock -q -d 1 -r "$RATE" ${PLAY_ARGS:-} "$CASE_DIR/$BAG" >"$OUT_DIR/rosbag_play.log" 2>&1 &
PLAY_PID=$!
PIDS+=("$PLAY_PID")
wait "$PLAY_PID" || { log "rosbag play failed (see $OUT_DIR/rosbag_play.log)"; exit 1; }
END=$(date +%s.%N)

# The recorder may still be resolving the last scans: wait until it has a
# row for every scan or its file stops growing for 5 s (at most 120 s).
rows() { local n; n=$(wc -l <"$OUT_DIR/trajectory.csv" 2>/dev/null || echo 1); echo $((n - 1)); }
last=-1; still=0
for _ in $(seq 1 1200); do
  now=$(rows)
  [ "$N_SCANS" -gt 0 ] && [ "$now" -ge "$N_SCANS" ] && break
  if [ "$now" -eq "$last" ]; then still=$((still + 1)); else still=0; fi
  [ $still -ge 50 ] && break
  last=$now
  sleep 0.1
done

# Node figures while it still runs (after the last scan: nothing left to do).
kill -0 "$NODE_PID" 2>/dev/null || { log "tag_amcl_node died during the run:"; tail -5 "$OUT_DIR/node.log" >&2; exit 1; }
CLK_TCK=$(getconf CLK_TCK)
STAT="$(cat "/proc/$NODE_PID/stat")"
read -r -a FIELDS <<<"${STAT##*) }"  # after "(comm) ": field 3 (state) is index 0
CPU_S=$(awk -v u="${FIELDS[11]}" -v s="${FIELDS[12]}" -v t="$CLK_TCK" 'BEGIN { printf "%.2f", (u + s) / t }')
UTIME_S=$(awk -v u="${FIELDS[11]}" -v t="$CLK_TCK" 'BEGIN { printf "%.2f", u / t }')
PEAK_KB=$(awk '/^VmHWM:/ { print $2 }' "/proc/$NODE_PID/status")

stop_pid "$RECORDER_PID"
stop_pid "$WATCH_PID"
stop_pid "$NODE_PID"
cleanup
trap - EXIT

WALL_S=$(awk -v a="$START" -v b="$END" 'BEGIN { printf "%.1f", b - a }')
DROPS=$(grep -c "dropped scan" "$OUT_DIR/node.log" || true)
OLDER=$(grep -c "older than the previous one" "$OUT_DIR/node.log" || true)
WARNS=$(grep -c "WARN" "$OUT_DIR/node.log" || true)
{
  echo "case: $CASE_NAME  bag: $CASE_DIR/$BAG  rate: $RATE  params: $PARAMS"
  echo "playback wall time: $WALL_S s"
  tail -n 1 "$OUT_DIR/recorder.log" | sed 's/^\[[^]]*\] *//'
  read -r PROCESSED UPDATES < "$OUT_DIR/node_counters.txt" 2>/dev/null || { PROCESSED="?"; UPDATES="?"; }
  echo "node: $PROCESSED of $N_SCANS scans processed (last /diagnostics: up to 1 s of bag time before the end), $UPDATES filter updates"
  echo "node warnings: $WARNS (dropped-scan warnings: $DROPS, 'older than the previous one': $OLDER; throttled, see $OUT_DIR/node.log)"
  echo "== relations error of map -> base_link from tf at each scan stamp (what a tf consumer gets):"
  "$PY" "$ROOT/tools/relations_error.py" --max-dt 0.0005 --json "$OUT_DIR/relations.json" \
    "$OUT_DIR/trajectory.csv" "$CASE_DIR/$RELATIONS"
  echo "== relations error of the node's estimate at each scan (map -> odom published for that"
  echo "   scan, at stamp + transform_tolerance $TOLERANCE s - 1 us, times odom -> base_link; what the offline tool records):"
  "$PY" "$ROOT/tools/relations_error.py" --max-dt 0.0005 --json "$OUT_DIR/relations_estimate.json" \
    "$OUT_DIR/trajectory_estimate.csv" "$CASE_DIR/$RELATIONS" || true
  echo "node CPU time: $CPU_S s (user $UTIME_S s)"
  echo "node peak RSS: $(awk -v k="$PEAK_KB" 'BEGIN { printf "%.1f", k / 1024 }') MiB (VmHWM $PEAK_KB kB)"
  echo "outputs: $OUT_DIR"
} 2>&1 | tee "$OUT_DIR/result.txt"
