#!/usr/bin/env bash
# The nodelet's benchmarks (docs/BENCHMARKS.md, "Node"): end-to-end latency of the LiStereo
# nodelet on a full-size replay at 10 Hz, next to ROS's stereo_image_proc on the same replay
# (the peer a user would otherwise run), and a soak of the nodelet's resident memory.
#
#   scripts/bench_node.sh latency [OUT]      ~2 min: one 10 s replay per pipeline
#   scripts/bench_node.sh soak [OUT] [SEC]   SEC (default 600) of looped replay, RSS start/end
#
# Environment: PROFILE=accurate (default) or fast, the launch files' profile (README, node section): the
# nodelet's results are OUT/listereo.json (accurate) or OUT/listereo_fast.json; LISTEREO_MODEL=FILE runs that
# model instead of the profile's (named by PROFILE all the same); PEERS=false (latency) skips stereo_image_proc;
# NODE_ARGS="precision:=float32 ..." adds launch arguments for the nodelet (an AVX2 figure on a bfloat16 CPU:
# ONEDNN_MAX_CPU_ISA=AVX2 NODE_ARGS=precision:=float32).
#
# Needs ros-stereo-image-proc for the peer (scripts/install_deps.sh --bench installs it).
# Results: OUT/*.json (one per pipeline) and OUT/*.cpu (samples: wall s, CPU ticks, RSS kB).
set -euo pipefail
mode="${1:-latency}"
out=$(mkdir -p "${2:-$(dirname "$0")/../out/bench_node}" && cd "${2:-$(dirname "$0")/../out/bench_node}" && pwd)
soak_s="${3:-600}"
source "$(dirname "$0")/ros_env.sh" "${LISTEREO_BENCH_PORT:-11572}"
profile="${PROFILE:-accurate}"
case "$profile" in
  accurate) name=listereo model="$root/models/listereo_lite.pt" ;;
  fast) name=listereo_fast model="$root/models/listereo_fast.pt" ;;
  *) echo "bench_node: PROFILE must be accurate or fast, not '$profile'" >&2; exit 2 ;;
esac
model="${LISTEREO_MODEL:-$model}"
[ -f "$model" ] || { echo "bench_node: no model at $model (PROFILE=$profile; LISTEREO_MODEL names another)" >&2; exit 1; }
frames=100  # 10 s at 10 Hz
bag="$out/sim_seed2000_${frames}.bag"
[ -f "$bag" ] || rosrun listereo listereo_sim --out "$bag" --frames $frames --seed 2000 >"$out/sim.log"
# image_geometry's StereoCameraModel (stereo_image_proc) asserts that both camera_infos name the
# same frame; kitti2bag's names differ per camera. The same replay with the right camera's
# messages in the left camera's frame (what stereo_image_proc expects; our nodelet takes both).
peer_bag="${bag%.bag}_one_frame_id.bag"
[ -f "$peer_bag" ] || /usr/bin/python3 - "$bag" "$peer_bag" <<'PY'
import sys, rosbag
left = None
with rosbag.Bag(sys.argv[2], "w") as out:
    for topic, msg, t in rosbag.Bag(sys.argv[1]).read_messages():
        if topic == "/kitti/camera_color_left/camera_info":
            left = msg.header.frame_id
        if topic.startswith("/kitti/camera_color_right/") and left:
            msg.header.frame_id = left
        out.write(topic, msg, t)
PY
# Debian's ros-stereo-image-proc ships the node and the nodelet libraries but no package.xml or
# nodelet_plugins.xml, so pluginlib cannot find its nodelets (nor image_proc's, which it loads):
# describe them in a package folder of our own on ROS_PACKAGE_PATH.
shim="$out/rospkg"
for pkg in image_proc stereo_image_proc; do
  mkdir -p "$shim/$pkg/lib"
  ln -sf "/usr/lib/x86_64-linux-gnu/lib$pkg.so.0d" "$shim/$pkg/lib/lib$pkg.so"
  printf '<package format="2"><name>%s</name><version>0.0.0</version><description>plugin description for the Debian library</description><maintainer email="none@example.com">none</maintainer><license>BSD</license><exec_depend>nodelet</exec_depend><export><nodelet plugin="${prefix}/nodelet_plugins.xml"/></export></package>\n' "$pkg" >"$shim/$pkg/package.xml"
done
plugins() {  # package, class names
  local pkg=$1; shift
  { echo "<library path=\"lib/lib$pkg\">"
    for c in "$@"; do echo "  <class name=\"$pkg/${c%%:*}\" type=\"$pkg::${c##*:}\" base_class_type=\"nodelet::Nodelet\"><description>$c</description></class>"; done
    echo "</library>"; } >"$shim/$pkg/nodelet_plugins.xml"
}
plugins image_proc debayer:DebayerNodelet rectify:RectifyNodelet crop_decimate:CropDecimateNodelet resize:ResizeNodelet
plugins stereo_image_proc disparity:DisparityNodelet point_cloud2:PointCloud2Nodelet
export ROS_PACKAGE_PATH="$shim:$ROS_PACKAGE_PATH"
kitti=(left/image_raw:=/kitti/camera_color_left/image_raw left/camera_info:=/kitti/camera_color_left/camera_info
       right/image_raw:=/kitti/camera_color_right/image_raw right/camera_info:=/kitti/camera_color_right/camera_info)
# The nodelet under test, on the same topics (the bag's kitti2bag names).
listereo=(roslaunch listereo listereo.launch profile:="$profile" model:="$model" left_image:=/kitti/camera_color_left/image_raw
          right_image:=/kitti/camera_color_right/image_raw left_info:=/kitti/camera_color_left/camera_info
          right_info:=/kitti/camera_color_right/camera_info velodyne_points:=/kitti/velo/pointcloud ${NODE_ARGS:-})

start_roscore "$out/roscore.log"
pids=()
cleanup() { kill "${pids[@]}" $core 2>/dev/null || true; wait 2>/dev/null || true; }
trap cleanup EXIT

# Samples a process every second until it exits: wall [s], utime+stime [ticks], VmRSS [kB].
sample() {  # pid file
  while [ -d "/proc/$1" ]; do
    read -r -a st <"/proc/$1/stat" || break
    echo "$(date +%s.%N) $((st[13] + st[14])) $(awk '/VmRSS/ {print $2}' "/proc/$1/status" 2>/dev/null)" >>"$2"
    sleep 1
  done
}
waitpid() {  # pattern: the pid of the process whose command line matches
  for _ in $(seq 100); do p=$(pgrep -f -n -- "$1") && { echo "$p"; return; }; sleep 0.1; done
  echo "bench_node: no process matches '$1'" >&2; return 1
}
# Waits (at most 60 s) until a topic has at least n subscribers.
inputs_subscribed() {  # topic n
  for _ in $(seq 120); do
    [ "$(rostopic info "$1" 2>/dev/null | sed -n '/^Subscribers:/,$p' | grep -c '^ \* ')" -ge "$2" ] && return
    sleep 0.5
  done
  echo "bench_node: fewer than $2 subscribers on $1 after 60 s" >&2; return 1
}
# Mean CPU use [% of one core] between the first sample at or after `start` (epoch s) and the last one.
cpu_use() {  # file start
  awk -v start="$2" -v hz="$(getconf CLK_TCK)" '$1 >= start && !a {a = 1; w0 = $1; c0 = $2}
    {w = $1; c = $2} END {printf "%.0f", (w > w0 ? 100 * (c - c0) / hz / (w - w0) : 0)}' "$1"
}

# One replay: the pipeline (a command in the background), its process pattern, the probe's topic and type.
replay() {  # name bag pattern topic type command...
  local name=$1 bag=$2 pattern=$3 topic=$4 type=$5
  shift 5
  rm -f "$out/$name.cpu"
  rosparam set /use_sim_time true
  "$@" >"$out/$name.log" 2>&1 &
  pids+=($!)
  local pid
  pid=$(waitpid "$pattern")
  sample "$pid" "$out/$name.cpu" &
  rosrun listereo listereo_latency_probe topic:="$topic" input:=/kitti/camera_color_left/image_raw _type:="$type" _out:="$out/$name.json" _skip:=5 \
    >"$out/$name.probe.log" 2>&1 &
  local probe=$!
  # Play once the pipeline listens: its model loaded and, lazy, it subscribed for the probe.
  inputs_subscribed /kitti/camera_color_left/image_raw 2
  local playing
  playing=$(date +%s.%N)
  rosbag play --clock --quiet "$bag" >"$out/$name.play.log" 2>&1
  sleep 2
  kill -INT "$probe"; wait "$probe" || true
  kill -INT "${pids[-1]}" 2>/dev/null; wait "${pids[-1]}" 2>/dev/null || true
  /usr/bin/python3 - "$out/$name.json" "$frames" "$(cpu_use "$out/$name.cpu" "$playing")" <<'PY'
import json, sys
path, frames, cpu = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
j = json.load(open(path))
j.update(frames_in=frames, frames_out=j["messages"], frames_not_output=frames - j["messages"], cpu_percent_of_one_core=cpu)
json.dump(j, open(path, "w"), indent=2)
print(f'{path}: median {j["latency_ms"]["median"]:.0f} ms, p95 {j["latency_ms"]["p95"]:.0f} ms, '
      f'{j["messages"]}/{frames} frames out, CPU {cpu} % of a core')
PY
}

if [ "$mode" = latency ]; then
  replay "$name" "$bag" 'DenseDepthNodelet' /listereo/depth/image image \
    "${listereo[@]}"
  [ "${PEERS:-true}" = false ] && exit 0
  # The peer, as shipped (block matching, 64 disparities) and with SGBM over the 192 px the network covers.
  replay stereo_image_proc_default "$peer_bag" '/stereo_image_proc/stereo_image_proc' /stereo/points2 cloud \
    env ROS_NAMESPACE=stereo rosrun stereo_image_proc stereo_image_proc "${kitti[@]}" _approximate_sync:=true
  replay stereo_image_proc_sgbm192 "$peer_bag" '/stereo_image_proc/stereo_image_proc' /stereo/points2 cloud \
    env ROS_NAMESPACE=stereo rosrun stereo_image_proc stereo_image_proc "${kitti[@]}" _approximate_sync:=true \
      _stereo_algorithm:=1 _disparity_range:=192 _correlation_window_size:=5
elif [ "$mode" = soak ]; then
  # Wall-clock replay, looped: stamps repeat, which the nodelet does not mind (static tf).
  rosparam set /use_sim_time false
  "${listereo[@]}" >"$out/soak.log" 2>&1 &
  pids+=($!)
  pid=$(waitpid 'DenseDepthNodelet')
  rm -f "$out/soak.cpu"
  sample "$pid" "$out/soak.cpu" &
  rostopic hz -w 50 /listereo/depth/image >"$out/soak.hz" 2>&1 &  # a subscriber: the nodelet is lazy
  pids+=($!)
  inputs_subscribed /kitti/camera_color_left/image_raw 1
  timeout "$soak_s" rosbag play --loop --quiet "$bag" >"$out/soak.play.log" 2>&1 || true
  /usr/bin/python3 - "$out/soak.cpu" "$out/soak.json" <<'PY'
import json, sys
rows = [(float(a), int(c)) for a, _, c in (l.split() for l in open(sys.argv[1]) if len(l.split()) == 3)]
t0, t1 = rows[0][0], rows[-1][0]
def mean_kb(a, b):  # mean RSS between a and b seconds after the start
    v = [r for t, r in rows if a <= t - t0 < b]
    return sum(v) / len(v)
# After the first minute (model and buffers allocated): the second minute against the last one, since the heap
# breathes with how many messages wait in the subscriber queues.
start, end = mean_kb(60, 120), mean_kb(t1 - t0 - 60, t1 - t0 + 1)
later = [r for t, r in rows if t - t0 >= 60]
j = dict(duration_s=t1 - t0, rss_minute2_kb=start, rss_last_minute_kb=end, rss_min_after_1min_kb=min(later),
         rss_max_after_1min_kb=max(later), growth_percent=100.0 * (end - start) / start)
json.dump(j, open(sys.argv[2], "w"), indent=2)
print(f'soak: RSS {start / 1024:.0f} MiB in minute 2, {end / 1024:.0f} MiB in the last minute of {j["duration_s"]:.0f} s '
      f'({j["growth_percent"]:+.1f} %); range after 1 min {min(later) / 1024:.0f}-{max(later) / 1024:.0f} MiB')
PY
  tail -3 "$out/soak.hz"
else
  echo "usage: $0 latency|soak [OUT] [SEC]"; exit 2
fi
