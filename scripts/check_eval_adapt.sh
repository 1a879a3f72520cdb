#!/usr/bin/env bash
# listereo_eval --adapt as a user runs it, on one synthetic frame with an untrained lite network: the
# network's row before and after 2 adaptation steps in one table, the adapted weights-only file in the
# report folder, the starting file untouched.
#   scripts/check_eval_adapt.sh LISTEREO_EVAL LISTEREO_INIT_MODEL MODEL_CONFIG     (ctest: eval_adapt)
set -euo pipefail
eval_tool=$1 init_tool=$2 model_config=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "check_eval_adapt: $*" >&2; cat "$tmp/log" >&2 2>/dev/null || true; exit 1; }

"$init_tool" --config "$model_config" --out "$tmp/start.pt" >"$tmp/log" 2>&1 || fail "listereo_init_model failed"
before=$(sha256sum <"$tmp/start.pt")
"$eval_tool" --sim-seed 3 --sim-frames 1 --methods nearest,listereo:"$tmp/start.pt" --adapt 2 --threads 2 \
  --visualize 0 --out "$tmp/report" >"$tmp/log" 2>&1 || fail "listereo_eval --adapt 2 failed"
summary="$tmp/report/summary.md"
grep -q '^| listereo:start |' "$summary" || fail "no row for the starting network in $summary"
grep -q '^| listereo:start_adapt2 |' "$summary" || fail "no row for the adapted network in $summary"
grep -q "adapted from start.pt on 1 evaluated frames' inputs .*: 2 steps, .* s/step" "$summary" ||
  fail "the adapted network's description does not say what was done"
[ -f "$tmp/report/start_adapt2.pt" ] || fail "no adapted file in the report folder"
[ "$(sha256sum <"$tmp/start.pt")" = "$before" ] || fail "the starting file was changed"
echo "check_eval_adapt: ok"
