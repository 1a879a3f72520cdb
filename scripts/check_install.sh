#!/usr/bin/env bash
# The install space works alone: installs the built package into a temporary prefix, then, with
# only that prefix and Debian's /usr on the ROS paths (no source tree, no devel space), converts the
# installed KITTI frame into a bag with the installed kitti_to_bag, starts the installed
# listereo.launch (default model: the installed one), plays the bag and waits for a depth image.
# Also checks the nodelet plugin was loaded from the prefix, and (the launch asks for a missing
# image transport) that the nodelet falls back to raw with an error naming the plugin, and that every
# installed tool answers --help (scripts/check_tools_help.sh). Run by ctest (install_space).
#   scripts/check_install.sh [BUILD_DIR]     (default: .ws/build)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:-$root/.ws/build}" && pwd)
tmp=$(mktemp -d "${TMPDIR:-/tmp}/listereo_install.XXXXXX")
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  rm -rf "$tmp"
}
trap cleanup EXIT
fail() { echo "check_install: $*" >&2; tail -n 40 "$tmp/launch.log" >&2 2>/dev/null || true; exit 1; }

prefix="$tmp/install"
cmake --install "$build" --prefix "$prefix" >"$tmp/install.log" 2>&1 || { cat "$tmp/install.log" >&2; fail "cmake --install failed"; }
share="$prefix/share/listereo"
for f in package.xml nodelet_plugins.xml launch/listereo.launch launch/replay.launch config/listereo.yaml \
         config/listereo.rviz models/listereo_lite.pt test/fixtures/kitti_object/lidar.bin; do
  [ -e "$share/$f" ] || fail "not installed: share/listereo/$f"
done
for exe in kitti_to_bag listereo_sim listereo_train listereo_adapt listereo_eval listereo_eval_node listereo_node listereo_project \
           listereo_bench listereo_init_model listereo_demo_recorder listereo_latency_probe listereo_replay_monitor listereo_rviz; do
  [ -x "$prefix/lib/listereo/$exe" ] || fail "not installed: lib/listereo/$exe"
done
[ -e "$prefix/lib/liblistereo_nodelets.so" ] || fail "not installed: lib/liblistereo_nodelets.so"

# A clean environment: the prefix and /usr only (Debian's ROS lives there), a private master and logs.
port=$((20000 + $$ % 20000))
env_clean=(env -i HOME="$tmp/home" PATH="$prefix/bin:/usr/bin:/bin" LANG=C.UTF-8
  ROS_PACKAGE_PATH="$prefix/share:/usr/share" CMAKE_PREFIX_PATH="$prefix:/usr" LD_LIBRARY_PATH="$prefix/lib"
  PYTHONPATH="$prefix/lib/python3/dist-packages" ROS_MASTER_URI="http://127.0.0.1:$port" ROS_IP=127.0.0.1
  ROS_HOME="$tmp/ros_home" ROS_LOG_DIR="$tmp/ros_home/log")
"${env_clean[@]}" "$root/scripts/check_tools_help.sh" "$prefix/lib/listereo" >"$tmp/help.log" 2>&1 ||
  { cat "$tmp/help.log" >&2; fail "an installed tool does not answer --help (scripts/check_tools_help.sh)"; }
run() { "${env_clean[@]}" "$@"; }
mkdir -p "$tmp/home"
found=$(run rospack find listereo) || fail "rospack does not find listereo in the install space"
[ "$found" = "$share" ] || fail "rospack finds listereo at $found, not in the install space $share"

# The tools find their data and config through the package path (no source-tree path compiled in).
(cd "$tmp" && run "$prefix/lib/listereo/listereo_project" --out "$tmp/proj" >"$tmp/project.log" 2>&1) ||
  { cat "$tmp/project.log" >&2; fail "installed listereo_project failed with its defaults"; }
run "$prefix/lib/listereo/listereo_train" --print-config >/dev/null 2>"$tmp/train.log" ||
  { cat "$tmp/train.log" >&2; fail "installed listereo_train cannot read its default config"; }

run "$prefix/lib/listereo/listereo_adapt" --help >/dev/null 2>"$tmp/adapt.log" ||
  { cat "$tmp/adapt.log" >&2; fail "installed listereo_adapt --help failed"; }

run "$prefix/lib/listereo/kitti_to_bag" object "$share/test/fixtures/kitti_object" -o "$tmp/frame.bag" >"$tmp/bag.log" 2>&1 ||
  { cat "$tmp/bag.log" >&2; fail "installed kitti_to_bag failed"; }

# Started without the shell function: $! is then the process itself (env execs it), which cleanup kills.
"${env_clean[@]}" roslaunch -p "$port" listereo listereo.launch left:=/kitti/camera_color_left right:=/kitti/camera_color_right \
  left_image:=/kitti/camera_color_left/image_raw right_image:=/kitti/camera_color_right/image_raw \
  velodyne_points:=/kitti/velo/pointcloud approximate_sync:=false image_transport:=listereo_no_such_plugin \
  >"$tmp/launch.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do run rostopic list >/dev/null 2>&1 && break; sleep 0.3; done
"${env_clean[@]}" rosbag play -q --loop "$tmp/frame.bag" >"$tmp/play.log" 2>&1 &
pids+=($!)
# One depth image (the nodelet subscribes its inputs once this listens); the model loads first.
# The launch asks for an image transport whose plugin does not exist: the nodelet must fall back to
# raw with an error naming it, not die at the first subscriber.
run timeout 100 rostopic echo -n 1 --noarr /listereo/depth/image/header >"$tmp/depth.log" 2>&1 ||
  fail "no depth image on /listereo/depth/image within 100 s"
grep -q "frame_id" "$tmp/depth.log" || fail "unexpected output: $(cat "$tmp/depth.log")"

grep -q "image_transport plugin 'listereo_no_such_plugin' is not installed" "$tmp/launch.log" ||
  fail "no error naming the missing image_transport plugin"

# The plugin the manager loaded is the installed one.
pid=$(run rosnode info /listereo/dense_depth 2>/dev/null | sed -n 's/^Pid: //p')
[ -n "$pid" ] || fail "no pid for /listereo/dense_depth"
grep -q "$prefix/lib/liblistereo_nodelets.so" "/proc/$pid/maps" || fail "the nodelet library was not loaded from $prefix"
if grep -E "$root/(src|\.ws)|/devel/lib" "/proc/$pid/maps" | grep -q listereo; then fail "a source/devel library was loaded"; fi
echo "check_install: depth image received from the install space ($prefix)"
