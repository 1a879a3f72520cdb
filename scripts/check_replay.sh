#!/usr/bin/env bash
# replay.launch on one bag, as a user runs it: the launch must end by itself (its monitor) after
# the nodelet's outputs for the bag's last frame are out.
#   scripts/check_replay.sh BAG [MODEL]     (the package on ROS_PACKAGE_PATH; ctest: replay_*)
set -euo pipefail
bag=$1
model=${2:-}
export PATH="/usr/bin:/bin:$PATH"
tmp=$(mktemp -d)
launch=""
trap '[ -n "$launch" ] && kill "$launch" 2>/dev/null; wait 2>/dev/null; rm -rf "$tmp"' EXIT
port=$((20000 + ($$ * 7) % 20000))
export ROS_MASTER_URI="http://127.0.0.1:$port" ROS_IP=127.0.0.1 ROS_HOME="$tmp" ROS_LOG_DIR="$tmp/log"
frames=$(python3 -c "import rosbag,sys; print(rosbag.Bag(sys.argv[1]).get_message_count('/kitti/camera_color_left/image_raw'))" "$bag")
roslaunch -p "$port" listereo replay.launch bag:="$bag" ${model:+model:="$model"} >"$tmp/replay.log" 2>&1 &
launch=$!
# The launch ends by itself; 240 s is far beyond a model load and a few frames on a loaded CI machine.
for _ in $(seq 480); do kill -0 "$launch" 2>/dev/null || break; sleep 0.5; done
if kill -0 "$launch" 2>/dev/null; then
  echo "check_replay: replay.launch on $bag did not end within 240 s" >&2; tail -n 30 "$tmp/replay.log" >&2; exit 1
fi
wait "$launch" || true
launch=""
if ! grep -q "frames out, the last included" "$tmp/replay.log"; then
  echo "check_replay: $bag ($frames frames): the last frame's outputs never came out" >&2
  tail -n 30 "$tmp/replay.log" >&2
  exit 1
fi
echo "check_replay: $bag ($frames frames): $(grep -o 'replay: [0-9]* of [0-9]* frames out[^(]*' "$tmp/replay.log" | tail -1)"
