#!/usr/bin/env bash
# vehicle.launch driver:=false on a bag, as on a Debian 12 vehicle whose drivers Debian does not package
# (velodyne, uvc_camera): the bag stands in for them, remapped to /velodyne_points and
# /stereo/{left,right}/image_raw + camera_info; vehicle.launch's own static transforms (tf2_ros's
# static_transform_publisher: Debian's tf2-tools; the poses from the bag's /tf_static, which is not played) and
# image_proc's debayer + rectify (libimage-proc-dev) feed the nodelet, and a depth image must come out.
#   scripts/check_vehicle.sh BAG [MODEL]     (the package on ROS_PACKAGE_PATH; ctest: vehicle_launch_bag)
set -euo pipefail
bag=$(realpath "$1")
model=${2:+$(realpath "$2")}  # absolute: the nodes run in ROS_HOME
export PATH="/usr/bin:/bin:$PATH"
tmp=$(mktemp -d)
pids=()
trap 'for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null; rm -rf "$tmp"' EXIT
port=$((20000 + ($$ * 11) % 20000))
export ROS_MASTER_URI="http://127.0.0.1:$port" ROS_IP=127.0.0.1 ROS_HOME="$tmp" ROS_LOG_DIR="$tmp/log"

# base_link -> the left camera's frame and -> the Velodyne's, as "x y z qx qy qz qw" (static_transform_publisher's
# quaternion form), composed from the bag's /tf_static (base_link -> camera_color_left -> velo_link).
mapfile -t tf < <(python3 - "$bag" <<'PY'
import sys, rosbag
def mul(a, b):  # quaternions (x, y, z, w)
    ax, ay, az, aw = a; bx, by, bz, bw = b
    return (aw*bx + ax*bw + ay*bz - az*by, aw*by - ax*bz + ay*bw + az*bx, aw*bz + ax*by - ay*bx + az*bw,
            aw*bw - ax*bx - ay*by - az*bz)
def rotate(q, v):
    x, y, z, _ = mul(mul(q, (v[0], v[1], v[2], 0.0)), (-q[0], -q[1], -q[2], q[3]))
    return (x, y, z)
edges = {}
for _, msg, _ in rosbag.Bag(sys.argv[1]).read_messages(topics=["/tf_static"]):
    for t in msg.transforms:
        r, p = t.transform.rotation, t.transform.translation
        edges[t.child_frame_id] = (t.header.frame_id, (p.x, p.y, p.z), (r.x, r.y, r.z, r.w))
def from_base(frame):  # base_link -> frame
    parent, p, q = edges[frame]
    if parent == "base_link":
        return p, q
    pp, pq = from_base(parent)
    return tuple(a + b for a, b in zip(pp, rotate(pq, p))), mul(pq, q)
camera = "camera_color_left"
lidar = next(c for c, (parent, _, _) in edges.items() if parent == camera and c.startswith("velo"))
for frame in (camera, lidar):
    p, q = from_base(frame)
    print(frame)
    print(" ".join("%.9f" % v for v in p + q))
PY
)
[ ${#tf[@]} -eq 4 ] || { echo "check_vehicle: no base_link -> camera_color_left -> velo* in $bag's /tf_static" >&2; exit 1; }

roslaunch -p "$port" listereo vehicle.launch driver:=false approximate_sync:=false \
  camera_frame:="${tf[0]}" camera_pose:="${tf[1]}" velodyne_frame:="${tf[2]}" velodyne_pose:="${tf[3]}" \
  ${model:+model:="$model"} >"$tmp/vehicle.log" 2>&1 &
pids+=($!)
# Subscribing to depth starts the lazy chain (nodelet -> rectify -> debayer); the player waits for it and loops,
# so a frame lost to a late subscription comes again (the nodelet processes a repeated set once).
python3 - >"$tmp/depth.txt" 2>&1 <<'PY' &
import math, struct, sys, time
import rosgraph, rospy
from sensor_msgs.msg import Image
end = time.time() + 240
while not rosgraph.Master("/check_vehicle").is_online():
    if time.time() > end: sys.exit("no master")
    time.sleep(0.2)
rospy.init_node("check_vehicle", disable_signals=True)
try:
    m = rospy.wait_for_message("/listereo/depth/image", Image, timeout=max(1.0, end - time.time()))
except rospy.ROSException as e:
    sys.exit("no depth image: %s" % e)
values = struct.unpack("<%df" % (m.width * m.height), m.data)
print("depth %dx%d %s, %.0f%% finite" % (m.width, m.height, m.encoding, 100.0 * sum(map(math.isfinite, values)) / len(values)))
PY
waiter=$!
pids+=($waiter)
rosbag play --loop --wait-for-subscribers -q \
  /kitti/camera_color_left/image_raw:=/stereo/left/image_raw /kitti/camera_color_left/camera_info:=/stereo/left/camera_info \
  /kitti/camera_color_right/image_raw:=/stereo/right/image_raw /kitti/camera_color_right/camera_info:=/stereo/right/camera_info \
  /kitti/velo/pointcloud:=/velodyne_points --bags="$bag" --topics /kitti/camera_color_left/image_raw \
  /kitti/camera_color_left/camera_info /kitti/camera_color_right/image_raw /kitti/camera_color_right/camera_info \
  /kitti/velo/pointcloud >"$tmp/play.log" 2>&1 &
pids+=($!)
# Until the depth image, or a node that cannot start (no need to wait out the timeout then).
broken="cannot launch node|Failed to load nodelet|required process .* has died"
while kill -0 "$waiter" 2>/dev/null && ! grep -qE "$broken" "$tmp/vehicle.log"; do sleep 0.5; done
status=0
if kill -0 "$waiter" 2>/dev/null; then status=1; else wait "$waiter" || status=$?; fi
if [ $status -ne 0 ] || grep -qE "$broken" "$tmp/vehicle.log"; then
  echo "check_vehicle: vehicle.launch driver:=false on $bag brought up no depth: $(cat "$tmp/depth.txt")" >&2
  grep -E "cannot launch|ERROR|FATAL|Failed to load" "$tmp/vehicle.log" | head -n 10 >&2 || true
  tail -n 20 "$tmp/vehicle.log" >&2
  exit 1
fi
echo "check_vehicle: vehicle.launch driver:=false on $bag: $(tail -n 1 "$tmp/depth.txt")"
