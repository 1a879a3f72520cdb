#!/usr/bin/env bash
# Trains a lite model from scratch on synthetic streets only (no real frame enters training, so every bundled
# real KITTI frame stays an unseen test frame), supervised on the streets' ground truth with the paper's
# photometric and smoothness terms beside it, with LiDAR pattern and image augmentation; the fill fusion's output
# with an RMSE L_depth (fusion_depth_loss rmse). The recipe of the shipped model (models/MODEL.md) and of
# docs/experiments.md, "Fill fusion with the exact fills".
#   scripts/train_synthetic_supervised.sh [OUT] [BUDGET_S] [MODEL_YAML] [INIT_WEIGHTS] [TRAIN_OPTION...]
#   (default out/synthetic_supervised, 3600 s of wall clock, config/model_lite.yaml (with the fill fusion),
#   from scratch; INIT_WEIGHTS: a model file to start from, e.g. an earlier run's, grafted by listereo_init_model;
#   TRAIN_OPTIONs go to listereo_train after the script's own and override them, e.g. --fusion-depth-loss l1)
# BUDGET_S in seconds stops the run at that wall-clock time (SIGINT: the trainer writes its checkpoint); NNNsteps
# (e.g. 2032steps) stops it after that many steps instead, and 0 runs all 40 epochs: a step budget repeats exactly
# on a machine of the same kind (one thread, the same seeds; `precision: auto` makes bfloat16 machines their own kind).
# The model is the checkpoint at the end of the budget, chosen by nothing else. Score it with scripts/eval_protocols.sh OUT/eval OUT/train/checkpoint.pt.
# Data (about 4.5 GB in OUT/data): 12 training streets of 30 frames whose rigs differ (camera height, focal
# length, image noise, LiDAR: hdl64, hdl32, vlp16), validation street 999 (watched, never in a loss), held-out
# test streets 1001 (hdl32) and 1003 (vlp16) besides eval_protocols.sh's 1000 and 1002.
# One LibTorch thread: with anything else running on the two cores, two threads ran 5-10x slower than one.
set -euo pipefail
out=$(mkdir -p "${1:-$(dirname "$0")/../out/synthetic_supervised}" &&
  cd "${1:-$(dirname "$0")/../out/synthetic_supervised}" && pwd)
budget=${2:-3600}
steps=()
if [[ "$budget" =~ ^([0-9]+)steps$ ]]; then
  steps=(--max-steps "${BASH_REMATCH[1]}")
  budget=0  # timeout 0: no time limit
elif ! [[ "$budget" =~ ^[0-9]+$ ]]; then
  echo "$(basename "$0"): BUDGET must be seconds or NNNsteps, not '$budget'" >&2
  exit 2
fi
source "$(dirname "$0")/ros_env.sh" "${LISTEREO_TRAIN_PORT:-11574}"
init=()
[ -z "${4:-}" ] || init=(--init-weights "$(realpath "$4")")
extra=("${@:5}")
model_yaml=$(realpath "${3:-$root/config/model_lite.yaml}")
mkdir -p "$out/data"

echo "== data (skipped where the bag exists)"
sim() { local bag=$1; shift; [ -f "$out/data/$bag" ] || rosrun listereo listereo_sim --out "$out/data/$bag" --threads 2 "$@" | tail -1; }
heights=(1.65 1.45 1.85 1.55 1.75 1.65 1.50 1.80 1.60 1.70 1.40 1.90)   # camera above the road [m]
fxs=(721.5377 650 780 700 740 690 760 721.5377 670 730 710 800)        # focal length [px] at 1242 px
noises=(1 2 1 3 1 2 1 2 3 1 2 1)                                       # image noise [8-bit levels]
lidars=(hdl64 hdl64 hdl64 hdl32 hdl64 hdl64 vlp16 hdl64 hdl64 hdl32 hdl64 vlp16)
for i in $(seq 0 11); do
  s=$((101 + i))
  sim "train_$s.bag" --frames 30 --seed "$s" --camera-height "${heights[$i]}" --fx "${fxs[$i]}" \
    --noise "${noises[$i]}" --lidar "${lidars[$i]}"
done
sim val_999.bag --frames 10 --seed 999
sim test_1001_hdl32.bag --frames 8 --seed 1001 --lidar hdl32
sim test_1003_vlp16.bag --frames 8 --seed 1003 --lidar vlp16

echo "== training, ${2:-3600}"
# Every second sample keeps all rings; the others emulate 32 and 16 beams (aug_ring_keep) and a lower LoS.
# The ground truth is the L_depth target, so the fill fusion learns what lies between the rings it was given.
timeout -s INT "$budget" rosrun listereo listereo_train --model-config "$model_yaml" \
  --output-dir "$out/train" --gt-topic /kitti/camera_color_left/depth_gt \
  --batch-size 4 --crop-width 352 --crop-height 368 --learning-rate 3e-4 --epochs 40 --lr-milestones "[25]" \
  "${init[@]}" "${steps[@]}" --fusion-depth-loss rmse --checkpoint-every 100 --val-bags "$out/data/val_999.bag" --val-max-frames 3 --seed 7 --threads 1 \
  --aug-ring-keep "[1,1,2,4]" --aug-los-min 0.6 --aug-flip 0.5 --aug-brightness 0.1 --aug-contrast 0.15 \
  --aug-gamma 0.15 --aug-colour 0.08 --aug-noise 0.01 --aug-blur 0.6 --aug-stereo-difference 0.2 \
  "${extra[@]}" "$out"/data/train_1*.bag > "$out/train.log" 2>&1 &
wait_budgeted $! "listereo_train" "$out/train.log"
tail -3 "$out/train.log"
echo "model: $out/train/checkpoint.pt"
