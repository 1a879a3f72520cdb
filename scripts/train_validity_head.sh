#!/usr/bin/env bash
# Grafts a validity head (8 channels) onto a trained model and fits it alone (train_only_validity: every other weight
# and BatchNorm statistic stays as loaded, so the depth is unchanged), on the synthetic streets of
# scripts/train_synthetic_supervised.sh (seeds 101-112, whole images), validated on street 999: the recipe of the
# shipped models' heads (models/MODEL.md, docs/training.md "The validity head").
#   scripts/train_validity_head.sh MODEL MODEL_YAML OUT [DATA]
#   (DATA: the folder with train_101..112.bag and val_999.bag, default OUT/../data as that script writes it)
# Writes OUT/train (the fit's checkpoint and logs) and OUT/model.pt (weights only, the file to ship).
set -euo pipefail
model=$(realpath "${1:?model file}")
model_yaml=$(realpath "${2:?model config}")
out=$(mkdir -p "${3:?output folder}" && cd "$3" && pwd)
data=$(realpath "${4:-$out/../data}")
source "$(dirname "$0")/ros_env.sh" "${LISTEREO_TRAIN_PORT:-11576}"
rosrun listereo listereo_init_model --config "$model_yaml" --validity-channels 8 --from "$model" --out "$out/init.pt"
# One LibTorch thread, as the training script (two ran slower beside anything else on two cores).
rosrun listereo listereo_train "$data"/train_1{01..12}.bag --val-bags "$data/val_999.bag" \
  --gt-topic /kitti/camera_color_left/depth_gt --init-weights "$out/init.pt" --train-only-validity true \
  --crop-width 0 --crop-height 0 --batch-size 2 --learning-rate 1e-3 --epochs 2 --val-max-frames 3 --threads 1 \
  --checkpoint-every 50 --output-dir "$out/train" > "$out/train.log" 2>&1
tail -2 "$out/train.log"
# Weights only (no optimiser state), the config with its head.
rosrun listereo listereo_init_model --config "$model_yaml" --validity-channels 8 --from "$out/train/model.pt" \
  --out "$out/model.pt"
echo "model: $out/model.pt"
