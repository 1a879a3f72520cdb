#!/usr/bin/env bash
# The mixed-precision training check (docs/experiments.md, "Channels-last, folded BatchNorm, bfloat16"): the
# same lite run (same seed, data, crops, batch) trained twice for STEPS steps, once as the reference
# (float32, NCHW) and once optimised (channels-last, precision PRECISION: bfloat16 autocast by default),
# and the two loss curves compared: the mean total loss of each block of 20 steps must stay within TOL
# (relative, default 0.05) of the reference's.
#   scripts/check_mixed_precision.sh [OUT] [STEPS] [PRECISION] [TOL]
#   (default out/mixed_precision, 500 steps, bfloat16, 0.05). Where the CPU has no bf16 (no avx512_bf16 or
#   amx_bf16 flag) bfloat16 is emulated and slow: pass PRECISION=float32 to check the layout alone, or fewer steps.
# Needs the build (make build). Data: one synthetic street of 20 frames (seed 1).
set -euo pipefail
out=$(mkdir -p "${1:-$(dirname "$0")/../out/mixed_precision}" && cd "${1:-$(dirname "$0")/../out/mixed_precision}" && pwd)
steps=${2:-500}
precision=${3:-bfloat16}
tol=${4:-0.05}
source "$(dirname "$0")/ros_env.sh" "${LISTEREO_MP_PORT:-11574}"

[ -f "$out/sim_seed1.bag" ] || rosrun listereo listereo_sim --out "$out/sim_seed1.bag" --frames 20 --seed 1 >"$out/sim.log"
run() {  # name, precision, channels_last
  rosrun listereo listereo_train "$out/sim_seed1.bag" --model-config "$root/config/model_lite.yaml" \
    --output-dir "$out/$1" --cache-dir "$out/cache" --batch-size 2 --max-steps "$steps" --epochs 1000 \
    --checkpoint-every 0 --seed 7 --threads 2 --precision "$2" --channels-last "$3" >"$out/$1.log" 2>&1
}
run reference float32 false
run optimised "$precision" true
/usr/bin/python3 - "$out/reference/train_log.csv" "$out/optimised/train_log.csv" "$tol" <<'PY'
import csv, sys
def curve(path):
    rows = list(csv.DictReader(open(path)))
    return [float(r["total"]) for r in rows], [float(r["samples_per_s"]) for r in rows]
(ref, ref_sps), (opt, opt_sps) = curve(sys.argv[1]), curve(sys.argv[2])
tol, block = float(sys.argv[3]), 20
n = min(len(ref), len(opt))
worst = 0.0
for b in range(0, n, block):
    r = sum(ref[b:b + block]) / len(ref[b:b + block]); o = sum(opt[b:b + block]) / len(opt[b:b + block])
    worst = max(worst, abs(o - r) / r)
    print(f"steps {b:4d}-{min(b + block, n) - 1:4d}: reference {r:.4f}  optimised {o:.4f}  ({(o - r) / r:+.2%})")
med = lambda v: sorted(v)[len(v) // 2]
print(f"{n} steps; largest block difference {worst:.2%} (tolerance {tol:.0%}); samples/s: reference "
      f"{med(ref_sps[1:]):.2f}, optimised {med(opt_sps[1:]):.2f} ({med(opt_sps[1:]) / med(ref_sps[1:]):.2f}x)")
sys.exit(0 if worst <= tol else 1)
PY
