#!/usr/bin/env bash
# The photometric-loss ablation (docs/experiments.md, "Training ablations"), reproducible: two lite
# models trained self-supervised from the same initialisation, data and settings, one with the
# photometric loss (beta 0.5, the paper) and one without (beta 0), side by side with one thread each
# for the same wall-clock budget (both share the machine alike), then scored with listereo_eval on
# held-out synthetic streets against the LiDAR-only IP-Basic and stereo-only SGBM baselines.
#   scripts/train_ablation.sh [OUT] [BUDGET_S] [MODEL_YAML] [CROP]
#   (default out/ablation, 3600 s, config/model_lite.yaml without its fill fusion (the paper's output, as in every
#   ablation in docs/experiments.md; written to OUT/model_lite_no_fill_fusion.yaml), 352x368 bottom crops:
#   WIDTHxHEIGHT; the 512x256 crops of the first runs never showed the network the image above the far band)
# RESUME=1 continues both runs from OUT/beta*/checkpoint.pt for another BUDGET_S (a 60-minute ablation in parts).
# LIDAR=vlp16 (or hdl32) renders the streets with that sensor instead of the HDL-64 (the cheap-LiDAR case: wide
# gaps between the rings, where only the photometric term supervises).
# Needs the build (make build). Data: 13 streets of 40 frames (seeds 1-13), validation street 999,
# held-out test streets 1000 and 1002 (8 frames each): about 6 GB in OUT.
set -euo pipefail
out=$(mkdir -p "${1:-$(dirname "$0")/../out/ablation}" && cd "${1:-$(dirname "$0")/../out/ablation}" && pwd)
budget=${2:-3600}
if [ -n "${3:-}" ]; then
  model_yaml=$(realpath "$3")
else
  model_yaml="$out/model_lite_no_fill_fusion.yaml"
  sed 's/^fill_fusion_channels:.*/fill_fusion_channels: 0          # off: the ablation compares the paper'"'"'s output/' \
    "$(dirname "$0")/../config/model_lite.yaml" > "$model_yaml"
fi
crop=${4:-352x368}
lidar=${LIDAR:-hdl64}
source "$(dirname "$0")/ros_env.sh" "${LISTEREO_ABLATION_PORT:-11573}"

echo "== data, $lidar (skipped where the bag exists)"
street() { [ -f "$out/data/sim_seed$1.bag" ] || rosrun listereo listereo_sim --out "$out/data/sim_seed$1.bag" --frames "$2" --seed "$1" --lidar "$lidar"; }
mkdir -p "$out/data"
for s in $(seq 1 13); do street "$s" 40; done
street 999 10
street 1000 8
street 1002 8

pids=()
echo "== training, beta 0.5 and beta 0, ${budget} s each, in parallel (SIGINT at the budget writes the checkpoint)"
for beta in 0.5 0; do
  resume=()
  if [ "${RESUME:-0}" = 1 ]; then resume=(--resume "$out/beta$beta/checkpoint.pt"); else : > "$out/beta$beta.log"; fi
  timeout -s INT "$budget" rosrun listereo listereo_train "${resume[@]}" --model-config "$model_yaml" \
    --output-dir "$out/beta$beta" --cache-dir "$out/cache" --batch-size 4 --crop-width "${crop%x*}" --crop-height "${crop#*x}" \
    --learning-rate 3e-4 --epochs 20 --lr-milestones "[14]" --checkpoint-every 100 \
    --val-bags "$out/data/sim_seed999.bag" --val-max-frames 3 --seed 7 --threads 1 --beta "$beta" \
    $(for s in $(seq 1 13); do echo "$out/data/sim_seed$s.bag"; done) >> "$out/beta$beta.log" 2>&1 &
  pids+=("$beta:$!")
done
failed=0
for run in "${pids[@]}"; do wait_budgeted "${run#*:}" "beta ${run%%:*}" "$out/beta${run%%:*}.log" || failed=1; done
[ "$failed" = 0 ] || exit 1

echo "== evaluation on the held-out streets 1000 and 1002"
# listereo_eval names a method by its checkpoint's file name: one name per run.
methods="nearest,ip_basic,sgbm"
for beta in 0.5 0; do
  cp "$out/beta$beta/checkpoint.pt" "$out/beta$beta.pt"
  methods="$methods,listereo:$out/beta$beta.pt,listereo_fused:$out/beta$beta.pt"  # no fill fusion: fused = the network
done
rosrun listereo listereo_eval --bag "$out/data/sim_seed1000.bag" --bag "$out/data/sim_seed1002.bag" \
  --methods "$methods" --out "$out/eval" --threads 2
echo "== $out/eval/summary.md"
sed -n '/^## LoS 1$/,/^## Methods/p' "$out/eval/summary.md"
