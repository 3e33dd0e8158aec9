#!/usr/bin/env bash
# ThreadSanitizer run, called by `scripts/sanitize.sh thread` with the TSan
# workspace sourced and TSAN_OPTIONS set: writes a short factory bag with
# tag_amcl_sim_bag, plays it through test/sanitizers/tsan_bag.launch (own
# master on a free port) and checks that every program did its work and
# exited cleanly. Sanitizer reports are counted by sanitize.sh.
# Usage: scripts/tsan_run.sh WS RESULTS_DIR   (TSAN_BAG=file reuses a bag it wrote)
{
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
set -o pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
WS="$1"; RESULTS="$2"
BAG_SECONDS="${TSAN_BAG_SECONDS:-10}"
RATE="${TSAN_RATE:-0.5}"
mkdir -p "$RESULTS"
BAG="$RESULTS/tsan_factory.bag"; OUT="$RESULTS/tsan_out.bag"
fail=0

t0=$(date +%s)
if [ -n "${TSAN_BAG:-}" ]; then
  cp "$TSAN_BAG" "$BAG"  # a bag written before (TSAN_BAG=path): skips the 2 min of rendering
elif ! nice -n 10 "$WS/devel/lib/tag_amcl/tag_amcl_sim_bag" --scenario "$ROOT/scenarios/factory.yaml" --output "$BAG" \
    --duration "$BAG_SECONDS" --camera-rate 10 > "$RESULTS/sim_bag.log" 2>&1; then
  echo "tsan: tag_amcl_sim_bag failed (see $RESULTS/sim_bag.log)"; exit 1
fi
echo "tsan: wrote a ${BAG_SECONDS} s factory bag in $(( $(date +%s) - t0 )) s"

PORT=$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("",0)); print(s.getsockname()[1])')
export ROS_MASTER_URI="http://localhost:$PORT" ROS_LOG_DIR="$RESULTS/ros_log"
# The probe ends (its 3 s wait included) before the bag does (8 s delay).
probe_seconds=$(/usr/bin/python3 -c "print(int($BAG_SECONDS / $RATE))")
t0=$(date +%s)
timeout 600 nice -n 10 roslaunch --port "$PORT" "$ROOT/test/sanitizers/tsan_bag.launch" \
  bag:="$BAG" out:="$OUT" rate:="$RATE" probe_seconds:="$probe_seconds" > "$RESULTS/roslaunch.log" 2>&1
echo "tsan: roslaunch exit $?, $(( $(date +%s) - t0 )) s"

# Every node must have exited on its own or on roslaunch's SIGINT, not died.
if grep -E "process has died|has died \[" "$RESULTS/roslaunch.log" | grep -v "player-" ; then
  echo "tsan: a node died (see $RESULTS/roslaunch.log)"; fail=1
fi
if grep -E "localization_panel_probe: .*states seen: *[A-Z]" "$RESULTS/roslaunch.log"; then :; else
  echo "tsan: the panel probe saw no status"; fail=1
fi
info=$(rosbag info "$OUT"* 2>/dev/null)
for topic in /tag_amcl/status /tag_amcl/landmarks/status /tag_seed; do
  n=$(echo "$info" | grep -E "^\s*(topics:)?\s*$topic " | grep -oE "[0-9]+ msgs" | grep -oE "[0-9]+")
  echo "tsan: $topic: ${n:-0} messages"
  if [ "${n:-0}" -eq 0 ]; then fail=1; fi
done
exit $fail
}
