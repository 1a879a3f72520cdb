#!/usr/bin/env bash
# Online adaptation through the nodelet (docs/BENCHMARKS.md, "Online adaptation"): a synthetic street
# seen by another sensor than the shipped model was trained with (a VLP-16, fx 600 px instead of
# 721.5, the camera 1.9 m above the road instead of 1.65), replayed in real time through
# evaluate.launch twice on one master, right after each other:
#   1. BASE_S seconds with online_adaptation:=false (the shipped weights: the reference error and latency),
#   2. ADAPT_S seconds with online_adaptation:=true (the adapter's defaults of config/listereo.yaml).
# The street is FRAMES distinct frames (rendering 10 minutes of them would take longer than the replay
# and ~30 GB), played in a loop (evaluate.launch loop:=true): the first and the last minute of phase 2
# score the same frames, before and after the adapter has seen them many times.
#
#   scripts/online_adaptation_replay.sh [OUT]       (~15 min: rendering, 2 + 10 min of replay)
#
# Env: FRAMES (600), BASE_S (120), ADAPT_S (600), SEED (21), MODEL (models/listereo_lite.pt).
# Results: OUT/summary.json, OUT/summary.md (with the online RMSE per minute); per phase
# OUT/<phase>/{summary.json,frames.csv} (the evaluator), OUT/<phase>.stats.csv (every FusionStats),
# OUT/<phase>.rss (wall s, VmRSS kB of the nodelet).
set -euo pipefail
out=$(mkdir -p "${1:-$(dirname "$0")/../out/online_adaptation}" && cd "${1:-$(dirname "$0")/../out/online_adaptation}" && pwd)
source "$(dirname "$0")/ros_env.sh" "${LISTEREO_ONLINE_PORT:-11573}"
frames=${FRAMES:-600} base_s=${BASE_S:-120} adapt_s=${ADAPT_S:-600} seed=${SEED:-21}
model="${MODEL:-$root/models/listereo_lite.pt}"
bag="$out/street_vlp16_fx600_h1.9_seed${seed}_${frames}.bag"
if [ ! -f "$bag" ]; then
  echo "rendering $frames frames into $bag"
  /usr/bin/time -f "rendering: %e s wall" rosrun listereo listereo_sim --out "$bag" --frames "$frames" --seed "$seed" \
    --lidar vlp16 --fx 600 --camera-height 1.9 >"$out/sim.log"
fi

start_roscore "$out/roscore.log"
launch="" echo_pid=""
cleanup() {
  for p in $echo_pid $launch; do kill -INT "$p" 2>/dev/null || true; done
  kill "$core" 2>/dev/null || true; wait 2>/dev/null || true
}
trap cleanup EXIT

phase() {  # name seconds online_adaptation
  local name=$1 seconds=$2 adapt=$3
  rm -rf "${out:?}/$name" "$out/$name.rss" "$out/$name.stats.csv"
  roslaunch listereo evaluate.launch bag:="$bag" model:="$model" device:=cpu loop:=true approximate_sync:=false \
    out:="$out/$name" online_adaptation:="$adapt" adaptation_output:="$out/$name.adapted.pt" >"$out/$name.log" 2>&1 &
  launch=$!
  local node=""
  for _ in $(seq 300); do node=$(pgrep -P "$launch" -f DenseDepthNodelet || true); [ -n "$node" ] && break; sleep 0.2; done
  [ -n "$node" ] || { echo "$name: the nodelet did not start, see $out/$name.log" >&2; return 1; }
  # Needs the workspace's Python messages (catkin_make builds them; a single C++ target does not).
  rostopic echo -p /listereo/stats >"$out/$name.stats.csv" 2>"$out/$name.stats.log" &
  echo_pid=$!
  local t0
  t0=$(date +%s)
  while [ $(($(date +%s) - t0)) -lt "$seconds" ] && [ -d "/proc/$node" ]; do
    echo "$(date +%s.%N) $(awk '/VmRSS/ {print $2}' "/proc/$node/status")" >>"$out/$name.rss"
    sleep 5
  done
  kill -INT "$echo_pid" 2>/dev/null || true
  kill -INT "$launch"; wait "$launch" || true  # the evaluator writes its report on the way down
  launch=""
  wait "$echo_pid" 2>/dev/null || true
  echo_pid=""
  [ -s "$out/$name.stats.csv" ] || { echo "$name: no FusionStats recorded, see $out/$name.stats.log" >&2; return 1; }
  [ -f "$out/$name/summary.json" ] || { echo "$name: no evaluator report, see $out/$name.log" >&2; return 1; }
}

phase without_adapter "$base_s" false
phase with_adapter "$adapt_s" true

/usr/bin/python3 - "$out" "$frames" "$seed" <<'PY'
import csv, json, statistics, sys
out, frames, seed = sys.argv[1], int(sys.argv[2]), sys.argv[3]

def scores(phase):
    with open(f"{out}/{phase}/frames.csv") as f:
        return [(float(r["wall_s"]), float(r["rmse_mm"]), float(r["mae_mm"])) for r in csv.DictReader(f)]

def window(rows, a, b):  # frames scored between a and b seconds after the first depth image
    w = [r for r in rows if a <= r[0] < b]
    return dict(frames=len(w), rmse_mm=statistics.mean(r[1] for r in w) if w else None,
                mae_mm=statistics.mean(r[2] for r in w) if w else None)

def stats(phase):
    with open(f"{out}/{phase}.stats.csv") as f:
        rows = list(csv.DictReader(f))
    col = lambda k: [float(r["field." + k]) for r in rows]
    last = rows[-1] if rows else {}
    s = dict(frames=len(rows), network_ms_median=statistics.median(col("network_ms")),
             total_ms_median=statistics.median(col("total_ms")), frames_dropped=int(last.get("field.frames_dropped", 0)))
    for k in ("adaptation_steps", "adaptation_reverts", "adaptation_weights_published", "adaptation_frames_dropped",
              "adaptation_frames_without_lidar", "adaptation_s_per_step", "adaptation_last_loss"):
        s[k] = float(last.get("field." + k, 0))
    return s

def rss(phase):
    rows = [tuple(map(float, l.split())) for l in open(f"{out}/{phase}.rss") if len(l.split()) == 2]
    t0, t1 = rows[0][0], rows[-1][0]
    minute2 = [r for t, r in rows if 60 <= t - t0 < 120]
    last = [r for t, r in rows if t >= t1 - 60]
    return dict(minute2_mb=statistics.mean(minute2) / 1024 if minute2 else None,
                last_minute_mb=statistics.mean(last) / 1024, max_mb=max(r for _, r in rows) / 1024)

j = {"street": f"listereo_sim --seed {seed} --lidar vlp16 --fx 600 --camera-height 1.9, {frames} frames, looped"}
for phase in ("without_adapter", "with_adapter"):
    rows = scores(phase)
    end = rows[-1][0] if rows else 0
    summary = json.load(open(f"{out}/{phase}/summary.json"))
    j[phase] = dict(all=window(rows, 0, 1e9), first_minute=window(rows, 0, 60), last_minute=window(rows, end - 60, end + 1),
                    per_minute=[window(rows, 60 * k, 60 * (k + 1)) for k in range(int(end // 60) + 1)],
                    duration_s=end, latency_ms_median=summary["latency_ms"]["median"], stats=stats(phase), rss=rss(phase))
a, b = j["without_adapter"], j["with_adapter"]
j["network_ms_ratio_with_to_without"] = b["stats"]["network_ms_median"] / a["stats"]["network_ms_median"]
j["total_ms_ratio_with_to_without"] = b["stats"]["total_ms_median"] / a["stats"]["total_ms_median"]
json.dump(j, open(f"{out}/summary.json", "w"), indent=2)
fmt = lambda v, f="{:.0f}": "–" if v is None else f.format(v)
lines = ["| | without the adapter | with the adapter |", "|---|---|---|",
         f"| replay [s] | {a['duration_s']:.0f} | {b['duration_s']:.0f} |",
         f"| online RMSE, first minute [mm] (frames) | {fmt(a['first_minute']['rmse_mm'])} ({a['first_minute']['frames']}) | {fmt(b['first_minute']['rmse_mm'])} ({b['first_minute']['frames']}) |",
         f"| online RMSE, last minute [mm] (frames) | {fmt(a['last_minute']['rmse_mm'])} ({a['last_minute']['frames']}) | {fmt(b['last_minute']['rmse_mm'])} ({b['last_minute']['frames']}) |",
         f"| online MAE, first / last minute [mm] | {fmt(a['first_minute']['mae_mm'])} / {fmt(a['last_minute']['mae_mm'])} | {fmt(b['first_minute']['mae_mm'])} / {fmt(b['last_minute']['mae_mm'])} |",
         f"| network_ms, median | {a['stats']['network_ms_median']:.0f} | {b['stats']['network_ms_median']:.0f} (x{j['network_ms_ratio_with_to_without']:.2f}) |",
         f"| total_ms (the worker's frame), median | {a['stats']['total_ms_median']:.0f} | {b['stats']['total_ms_median']:.0f} (x{j['total_ms_ratio_with_to_without']:.2f}) |",
         f"| end-to-end latency, median [ms] | {a['latency_ms_median']:.0f} | {b['latency_ms_median']:.0f} |",
         f"| frames out / dropped by the node | {a['stats']['frames']} / {a['stats']['frames_dropped']} | {b['stats']['frames']} / {b['stats']['frames_dropped']} |",
         f"| adapter steps / publishes / reverts | – | {b['stats']['adaptation_steps']:.0f} / {b['stats']['adaptation_weights_published']:.0f} / {b['stats']['adaptation_reverts']:.0f} |",
         f"| adapter s/step | – | {b['stats']['adaptation_s_per_step']:.1f} |",
         f"| RSS minute 2 / last minute / max [MiB] | {fmt(a['rss']['minute2_mb'])} / {fmt(a['rss']['last_minute_mb'])} / {fmt(a['rss']['max_mb'])} | {fmt(b['rss']['minute2_mb'])} / {fmt(b['rss']['last_minute_mb'])} / {fmt(b['rss']['max_mb'])} |"]
per_minute = lambda p: " ".join(f"{fmt(m['rmse_mm'])} ({m['frames']})" for m in p["per_minute"])
lines += ["", f"Online RMSE [mm] (frames) per minute, without the adapter: {per_minute(a)}",
          f"with the adapter: {per_minute(b)}"]
open(f"{out}/summary.md", "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
PY
