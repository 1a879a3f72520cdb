#!/usr/bin/env bash
# Parses every launch file with roslaunch (no master, no drivers needed: --nodes / --args resolve
# the arguments, the includes and the node command lines) and checks what the vehicle and replay
# launches start, the image_pipeline remaps and the rviz config built from launch arguments.
# Run by ctest (launch_files) with the package on ROS_PACKAGE_PATH.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
export PATH="/usr/bin:/bin:$PATH"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export ROS_HOME="$tmp" ROS_LOG_DIR="$tmp/log"
failed=0
fail() { echo "check_launch: $*" >&2; failed=1; }
expect() {  # file, text: the output holds the text
  grep -qF -- "$2" "$1" || fail "$(basename "$1" .out): expected '$2' in: $(tr '\n' ' ' < "$1")"
}
L() { local out="$tmp/$1.out"; shift; roslaunch "$@" >"$out" 2>&1 || fail "roslaunch $* failed: $(cat "$out")"; }

# Every launch file parses with its required arguments.
L listereo --nodes listereo listereo.launch
L replay --nodes listereo replay.launch bag:=/x.bag rviz:=true
L replay_loop --nodes listereo replay.launch bag:=/x.bag loop:=true
L demo --nodes listereo demo.launch bag:=/x.bag out:=/tmp/x
L evaluate --nodes listereo evaluate.launch bag:=/x.bag
L train --nodes listereo train.launch bags:=/x.bag
L rviz --nodes listereo rviz.launch
L vehicle --nodes listereo vehicle.launch velodyne_calibration:=/x.yaml rviz:=true

# The vehicle: Velodyne driver + pointcloud, a stereo driver, stereo_image_proc's rectification, listereo, rviz.
for n in /vehicle_manager /base_to_velodyne /base_to_camera /velodyne_driver /velodyne_transform /stereo/camera \
         /stereo/left_rectify_color /stereo/right_rectify_color /listereo/dense_depth /rviz; do
  expect "$tmp/vehicle.out" "$n"
done
L vehicle_args --args /listereo/dense_depth listereo vehicle.launch velodyne_calibration:=/x.yaml
expect "$tmp/vehicle_args.out" "load listereo/DenseDepthNodelet /vehicle_manager"
expect "$tmp/vehicle_args.out" "left/image_rect_color:=/stereo/left/image_rect_color"
expect "$tmp/vehicle_args.out" "velodyne_points:=/velodyne_points"
L vehicle_velo --args /velodyne_transform listereo vehicle.launch velodyne_calibration:=/x.yaml
expect "$tmp/vehicle_velo.out" "load velodyne_pointcloud/TransformNodelet vehicle_manager"
L vehicle_rect --args /stereo/left_rectify_color listereo vehicle.launch velodyne_calibration:=/x.yaml
expect "$tmp/vehicle_rect.out" "image_rect:=left/image_rect_color"

# image_pipeline's output names on request.
L pipeline_names --args /listereo/dense_depth listereo listereo.launch image_pipeline_names:=true
expect "$tmp/pipeline_names.out" "points:=points2"
expect "$tmp/pipeline_names.out" "depth/image:=depth_registered/image_rect"

# Replay: the player waits for the node, is held at the end, the monitor ends the launch; no monitor when looping.
expect "$tmp/replay.out" "/replay_monitor"
grep -q "/replay_monitor" "$tmp/replay_loop.out" && fail "replay.launch loop:=true starts the monitor"
L replay_player --args /player listereo replay.launch bag:=/x.bag
expect "$tmp/replay_player.out" "--keep-alive --wait-for-subscribers"
expect "$tmp/replay_player.out" "--topics /tf_static /kitti/camera_color_left/image_raw"
# The newer kitti2bag layout, by one argument.
L replay_new --args /player listereo replay.launch bag:=/x.bag layout:=camera_color
expect "$tmp/replay_new.out" "/kitti/camera_color/left/image_rect_color /kitti/camera_color/left/camera_info /kitti/camera_color/right/image_rect_color"
L replay_new_node --args /listereo/dense_depth listereo replay.launch bag:=/x.bag layout:=camera_color
expect "$tmp/replay_new_node.out" "left/image_rect_color:=/kitti/camera_color/left/image_rect_color"
L replay_sync --dump-params listereo replay.launch bag:=/x.bag
expect "$tmp/replay_sync.out" "/listereo/dense_depth/approximate_sync: false"

# rviz follows the launch arguments (topics, the nodelet's namespace, the fixed frame).
L rviz_args --args /rviz listereo vehicle.launch velodyne_calibration:=/x.yaml rviz:=true
expect "$tmp/rviz_args.out" "--fixed-frame base_link --ns listereo --left-image /stereo/left/image_rect_color --velodyne-points /velodyne_points"
"$root/nodes/listereo_rviz" --print --config "$root/config/listereo.rviz" --fixed-frame base_link --ns car/listereo \
  --left-image /stereo/left/image_rect_color --velodyne-points /velodyne_points >"$tmp/rviz_config.out"
for t in "Fixed Frame: base_link" "Topic: /car/listereo/points" "Image Topic: /car/listereo/depth/image" \
         "Image Topic: /stereo/left/image_rect_color" "Topic: /velodyne_points"; do
  expect "$tmp/rviz_config.out" "$t"
done
grep -q "/kitti/\|velo_link" "$tmp/rviz_config.out" && fail "the rviz config still names a /kitti topic or velo_link"
[ $failed -eq 0 ] && echo "check_launch: all launch files parse; vehicle, replay, rviz and remaps as expected"
exit $failed
