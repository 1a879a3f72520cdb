#!/usr/bin/env bash
# The evaluation tables of docs/BENCHMARKS.md and models/MODEL.md, reproducible: the bundled
# real KITTI frames and held-out synthetic streets, every hold-out protocol of listereo_eval
# (eval/holdout.h), nearest fill, IP-Basic, SGBM (two configurations), the two classical fusions of SGBM-HH and
# IP-Basic, and a LiStereo checkpoint (as the node publishes it, its fused output without anchoring, and the
# network's own depth before its fill fusion) in one listereo_eval run per table, scored as the KITTI devkit does.
#   scripts/eval_protocols.sh [OUT] [CHECKPOINT]     (default out/eval_protocols, models/listereo_lite.pt)
# SEEN="kitti_object.bag,..." names the bags the checkpoint saw in training (default: none; the shipped model saw
# no real frame, models/MODEL.md); the reports mark each frame seen or unseen. COMPARE=OTHER.pt adds another checkpoint's
# rows (its three outputs) to every table, measured in the same run. PRECISION=float32|bfloat16 (default auto, as the
# node: bfloat16 layers on a CPU that has them) for the checkpoints. Needs the build (make build).
set -euo pipefail
out=$(mkdir -p "${1:-$(dirname "$0")/../out/eval_protocols}" && cd "${1:-$(dirname "$0")/../out/eval_protocols}" && pwd)
source "$(dirname "$0")/ros_env.sh" "${LISTEREO_EVAL_PORT:-11575}"
model=$(realpath "${2:-$root/models/listereo_lite.pt}")
seen=${SEEN-}
data="$root/test/fixtures"
methods="nearest,ip_basic,sgbm,sgbm_hh,fusion_range,fusion_disagree"
methods="$methods,listereo:$model,listereo_fused:$model,listereo_net:$model"
if [ -n "${COMPARE:-}" ]; then
  other=$(realpath "$COMPARE")
  methods="$methods,listereo:$other,listereo_fused:$other,listereo_net:$other"
fi

echo "== bags (skipped where they exist)"
[ -f "$out/kitti_object.bag" ] || rosrun listereo kitti_to_bag object "$data/kitti_object" -o "$out/kitti_object.bag"
[ -f "$out/kitti_0023.bag" ] ||
  rosrun listereo kitti_to_bag raw "$data/kitti_raw/2011_09_26/2011_09_26_drive_0023_sync" -o "$out/kitti_0023.bag"
for s in 1000 1002; do
  [ -f "$out/sim_seed$s.bag" ] || rosrun listereo listereo_sim --out "$out/sim_seed$s.bag" --frames 8 --seed "$s"
done
# Held-out streets seen by a 32- and a 16-beam sensor (the same streets as scripts/train_synthetic_supervised.sh's test bags).
[ -f "$out/sim_seed1001_hdl32.bag" ] ||
  rosrun listereo listereo_sim --out "$out/sim_seed1001_hdl32.bag" --frames 8 --seed 1001 --lidar hdl32
[ -f "$out/sim_seed1003_vlp16.bag" ] ||
  rosrun listereo listereo_sim --out "$out/sim_seed1003_vlp16.bag" --frames 8 --seed 1003 --lidar vlp16

# JOBS=N runs N tables at a time (each with THREADS LibTorch threads, default 1 when JOBS > 1): on two cores
# two single-threaded evaluations finish sooner than one with two threads beside other work.
jobs=${JOBS:-1}
threads=${THREADS:-$([ "$jobs" -gt 1 ] && echo 1 || echo 2)}
rm -f "$out"/*.status  # an earlier run's
run() {  # name, listereo_eval arguments...
  local name=$1
  shift
  echo "== $name"
  # A finished table's status is kept in $out/NAME.status (read at the end), so waiting here loses none.
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || :; done
  (
    rc=0
    rosrun listereo listereo_eval --methods "$methods" --seen-in-training "$seen" --visualize 1 --threads "$threads" \
      --precision "${PRECISION:-auto}" \
      --out "$out/$name" "$@" > "$out/$name.log" 2>&1 || rc=$?
    echo "$rc" > "$out/$name.status"
  ) &
}
# The object frame has the real HDL-64 scan: whole rings withheld, and a 16-beam sensor emulated.
run object_rings4 --bag "$out/kitti_object.bag" --holdout rings:4
run object_rings2 --bag "$out/kitti_object.bag" --holdout rings:2
run object_input_rings4 --bag "$out/kitti_object.bag" --holdout input-rings:4
run object_pixels --bag "$out/kitti_object.bag" --holdout pixels:0.2
# Both real bags together, the table of models/MODEL.md.
run real_pixels --bag "$out/kitti_object.bag" --bag "$out/kitti_0023.bag" --holdout pixels:0.2
# Drive 0023 carries only the projected scan (velodyne_raw): scan lines of the image withheld.
run raw0023_rows4 --bag "$out/kitti_0023.bag" --holdout rows:4
run raw0023_rows2 --bag "$out/kitti_0023.bag" --holdout rows:2
run raw0023_pixels --bag "$out/kitti_0023.bag" --holdout pixels:0.2
# Held-out synthetic streets, scored on their ground truth: the whole HDL-64 scan as input, then thinned.
run sim_all --bag "$out/sim_seed1000.bag" --bag "$out/sim_seed1002.bag"
run sim_input_rings2 --bag "$out/sim_seed1000.bag" --bag "$out/sim_seed1002.bag" --holdout input-rings:2
run sim_input_rings4 --bag "$out/sim_seed1000.bag" --bag "$out/sim_seed1002.bag" --holdout input-rings:4
run sim_hdl32 --bag "$out/sim_seed1001_hdl32.bag"
run sim_vlp16 --bag "$out/sim_seed1003_vlp16.bag"

wait
failed=0
for status in "$out"/*.status; do
  if [ "$(cat "$status")" != 0 ]; then
    echo "$(basename "$status" .status) failed (exit $(cat "$status")): ${status%.status}.log" >&2
    failed=1
  fi
done
# The tables of docs/BENCHMARKS.md, "Accuracy", from every table's summary.json.
python3 "$root/scripts/eval_tables.py" "$out" > "$out/tables.md"
cat "$out/tables.md"
echo "== done: $out/tables.md, $out/*/summary.md"
exit "$failed"
