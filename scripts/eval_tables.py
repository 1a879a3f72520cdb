#!/usr/bin/env python3
"""docs/BENCHMARKS.md's accuracy tables from one scripts/eval_protocols.sh run (its summary.json files):

    scripts/eval_tables.py OUT > tables.md

Table 1: RMSE / MAE [mm] per test set and protocol, one column per method in the order of the first table's
run (the baselines, then each checkpoint's listereo, listereo_fused, listereo_net); bold = the best RMSE among the
baselines and the first checkpoint's three outputs. Table 2: invented geometry (the sky share of synthetic ground
truth's "no surface" given a depth, below 15 and 30 m; published points more than 1 m above the lens within 15 m
ahead that no input return supports, summed over the row's frames), coverage and the 40-80 m band, for the rows and
methods where they say something."""
import json
import os
import sys

# (test set, protocol, eval_protocols.sh's table name), in its order.
ROWS = [
    ("KITTI object frame", "`rings:4`", "object_rings4"),
    ("", "`rings:2`", "object_rings2"),
    ("", "`input-rings:4` (16 beams)", "object_input_rings4"),
    ("", "`pixels:0.2`", "object_pixels"),
    ("KITTI drive 0023, 7 frames", "`rows:4`", "raw0023_rows4"),
    ("", "`rows:2`", "raw0023_rows2"),
    ("", "`pixels:0.2`", "raw0023_pixels"),
    ("synthetic streets 1000 + 1002, 16 frames", "all 64 rings in", "sim_all"),
    ("", "`input-rings:2` (32 beams)", "sim_input_rings2"),
    ("", "`input-rings:4` (16 beams)", "sim_input_rings4"),
    ("synthetic street 1001, HDL-32, 8 frames", "all 32 rings in", "sim_hdl32"),
    ("synthetic street 1003, VLP-16, 8 frames", "all 16 rings in", "sim_vlp16"),
]
GEOMETRY_TABLES = {"object_rings4", "object_rings2", "object_input_rings4", "raw0023_rows4", "sim_all",
                   "sim_input_rings4", "sim_hdl32", "sim_vlp16"}
GEOMETRY_METHODS = ("nearest", "ip_basic", "sgbm_hh", "fusion_range")  # besides every checkpoint's listereo(_fused)
FAR_BAND = (40.0, 80.0)  # [m]


def load(out, table):
    path = os.path.join(out, table, "summary.json")
    if not os.path.exists(path):
        return None
    return {r["method"]: r for r in json.load(open(path))["results"]}


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = sys.argv[1]
    tables = {t: load(out, t) for _, _, t in ROWS}
    first = next((r for r in tables.values() if r), None)
    if first is None:
        sys.exit(f"eval_tables.py: no summary.json under {out}")
    methods = list(first)
    checkpoints = [m for m in methods if m.startswith("listereo:")]
    scored = set(methods[:methods.index(checkpoints[0]) + 3] if checkpoints else methods)  # bold among these

    print("| test set | protocol | " + " | ".join(methods) + " |")
    print("|---|---|" + "---|" * len(methods))
    for name, protocol, t in ROWS:
        res = tables[t]
        if res is None:
            print(f"| {name} | {protocol} | " + " | ".join(["(not run)"] * len(methods)) + " |")
            continue
        best = min(res[m]["mean"]["rmse_mm"] for m in methods if m in scored and m in res)
        cells = []
        for m in methods:
            if m not in res:
                cells.append("–")
                continue
            mean = res[m]["mean"]
            cell = f"{mean['rmse_mm']:.0f} / {mean['mae_mm']:.0f}"
            cells.append(f"**{cell}**" if m in scored and mean["rmse_mm"] == best else cell)
        print(f"| {name} | {protocol} | " + " | ".join(cells) + " |")

    print()
    print("| table | protocol | method | sky given a depth [%] | below 15 m [%] | below 30 m [%] | unsupported points "
          "| coverage | 40–80 m RMSE / mean signed error [mm] |")
    print("|---|---|---|---|---|---|---|---|---|")
    for _, protocol, t in ROWS:
        res = tables[t]
        if t not in GEOMETRY_TABLES or res is None:
            continue
        for m in methods:
            if m not in GEOMETRY_METHODS and m.split(":")[0] not in ("listereo", "listereo_fused"):
                continue
            r = res[m]
            ig = r.get("invented_geometry", {})
            if ig.get("no_surface_pixels"):
                sky = [f"{100 * ig[k]:.2f}" for k in ("no_surface_given_depth", "no_surface_below_15m",
                                                      "no_surface_below_30m")]
            else:
                sky = ["–"] * 3  # no dense ground truth: no "no surface" to count
            far = next((b for b in r["bins"] if (b["min_m"], b["max_m"]) == FAR_BAND), None)
            far_cell = f"{far['rmse_mm']:.0f} / {far['bias_mm']:+.0f}" if far and far["pixels"] else "–"
            print(f"| {t} | {protocol} | {m} | {' | '.join(sky)} | {ig.get('unsupported_points_ahead', '–')} "
                  f"| {r['mean']['coverage']:.4f} | {far_cell} |")


if __name__ == "__main__":
    main()
