#!/usr/bin/env bash
# The README's main job (run by `make demo` after the build): turns the bundled real KITTI frames
# into bags, generates a held-out synthetic sequence, replays each through the LiStereo nodelet
# with the shipped model, records colourized depth / PLY clouds / panels, and scores LiStereo
# against the classical baselines. Everything lands in OUT (default out/demo).
set -euo pipefail
out=$(mkdir -p "${1:-$(dirname "$0")/../out/demo}" && cd "${1:-$(dirname "$0")/../out/demo}" && pwd)
source "$(dirname "$0")/ros_env.sh" "${LISTEREO_DEMO_PORT:-11571}"
model="${LISTEREO_MODEL:-$root/models/listereo_lite.pt}"
data="$root/test/fixtures"
[ -f "$model" ] || { echo "demo: no model at $model (set LISTEREO_MODEL)"; exit 1; }

echo "== 1/4 bags from the bundled KITTI frames and a synthetic sequence"
rosrun listereo kitti_to_bag object "$data/kitti_object" -o "$out/kitti_object.bag"
rosrun listereo kitti_to_bag raw "$data/kitti_raw/2011_09_26/2011_09_26_drive_0023_sync" -o "$out/kitti_0023.bag"
# Seed 1000 is never used for training (models/MODEL.md): a held-out street.
rosrun listereo listereo_sim --out "$out/sim_seed1000.bag" --frames 8 --seed 1000

echo "== 2/4 replay through the nodelet (roscore on $ROS_MASTER_URI)"
start_roscore "$out/roscore.log"
trap 'kill $core 2>/dev/null; wait $core 2>/dev/null || true' EXIT
replay() {  # bag, folder, lidar input
  roslaunch listereo demo.launch bag:="$1" out:="$out/$2" model:="$model" lidar_input:="$3" \
    rviz:="${LISTEREO_RVIZ:-false}" >"$out/$2.log" 2>&1 || { echo "demo: replay of $1 failed, see $out/$2.log"; exit 1; }
  echo "   $2: $(ls "$out/$2"/*_depth.png | wc -l) frames -> $out/$2"
}
replay "$out/kitti_object.bag" kitti_object cloud
replay "$out/kitti_0023.bag" kitti_0023 sparse_depth
replay "$out/sim_seed1000.bag" sim_seed1000 cloud

echo "== 3/4 evaluation against the baselines (listereo_eval)"
# As the node publishes it (anchored), its fused output without anchoring, and the network before its fill fusion.
methods="nearest,ip_basic,sgbm,listereo:$model,listereo_fused:$model,listereo_net:$model"
# The shipped model saw no real frame in training (models/MODEL.md); LISTEREO_SEEN names the bags another model saw,
# and the report marks their frames seen.
seen=${LISTEREO_SEEN-}
rosrun listereo listereo_eval --bag "$out/kitti_object.bag" --bag "$out/kitti_0023.bag" --methods "$methods" \
  --seen-in-training "$seen" \
  --out "$out/eval_kitti" --visualize 2
rosrun listereo listereo_eval --bag "$out/sim_seed1000.bag" --methods "$methods" --out "$out/eval_sim" --visualize 2

echo "== 4/4 done: $out"
echo "   pictures: $out/kitti_object/frame_0000_panel.png, clouds: $out/*/frame_*.ply"
echo "   real KITTI, held-out LiDAR:  $out/eval_kitti/summary.md"
echo "   synthetic, ground truth:     $out/eval_sim/summary.md"
sed -n '/^## LoS 1$/,/^## RMSE/p' "$out/eval_kitti/summary.md"
