#!/usr/bin/env bash
# A headless rviz screenshot of a replay (docs/rviz_replay.png, shown in the README): Xvfb,
# replay.launch with rviz (config/listereo.rviz: dense cloud in RGB, the Velodyne scan, the
# images), and one capture of the screen (rviz's default window, 1280x800) once the dense cloud is drawn.
#
#   scripts/rviz_screenshot.sh [BAG] [PNG] [VIEW]   default: the bundled real KITTI object frame, chase view
#   (VIEW side: from the right of the vehicle, level with the lens: docs/rviz_side.png)
#
# Needs xvfb, x11-apps (xwd) and imagemagick (convert): scripts/install_deps.sh --bench.
set -euo pipefail
source "$(dirname "$0")/ros_env.sh" "${LISTEREO_RVIZ_PORT:-11573}"
work=$(mkdir -p "$root/out/rviz" && cd "$root/out/rviz" && pwd)
bag="${1:-}"; bag="${bag:-$work/kitti_object.bag}"
png="${2:-}"; png="${png:-$root/docs/rviz_replay.png}"
view="${3:-chase}"
[ -f "$bag" ] || rosrun listereo kitti_to_bag object "$root/test/fixtures/kitti_object" -o "$bag"

display=:${LISTEREO_XVFB_DISPLAY:-97}
Xvfb "$display" -screen 0 1280x800x24 -nolisten tcp >"$work/xvfb.log" 2>&1 &
xvfb=$!
launch=
trap 'kill $launch ${core:-} $xvfb 2>/dev/null; wait 2>/dev/null || true' EXIT
start_roscore "$work/roscore.log"

# Software OpenGL (llvmpipe) in Xvfb; the one-frame bag plays once, the cloud stays on screen.
# It plays once the nodelet listens (rviz subscribing to the cloud wakes the lazy nodelet).
DISPLAY=$display LIBGL_ALWAYS_SOFTWARE=1 roslaunch listereo replay.launch bag:="$bag" rviz:=true rviz_view:="$view" monitor:=false >"$work/replay.log" 2>&1 &
launch=$!
for _ in $(seq 120); do  # the dense cloud has been published
  rostopic echo -n 1 /listereo/points/header/stamp >/dev/null 2>&1 && break
  sleep 1
done &
hold=$!
sleep 15
wait $hold || true
sleep "${LISTEREO_RVIZ_SETTLE:-8}"  # rviz draws it
xwd -root -display "$display" -silent | convert xwd:- "$png"
echo "wrote $png"
