#!/usr/bin/env bash
# The built-in model's data and training until a wall-clock deadline: renders the synthetic
# BOP dataset (unless present), then runs train_default.sh with the time left split
# 55 % estimator, 17 % refiner, the rest segmentation.
# Usage: build_default_model.sh DEADLINE(e.g. 23:55) [SCENES] [DATA] [RUN_DIR]
# (MODEL_CONFIG is passed on to train_default.sh)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
deadline=$(date -d "$1" +%s)
scenes="${2:-1000}"
data="${3:-$root/data/synth}"
run="${4:-$root/runs/default}"
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$root/target-train}"
if [[ ! -f "$data/models/models_info.json" ]]; then
  echo "$(date -Is) synth: $scenes scenes into $data"
  (cd "$root" && cargo run --release -p densegrasp -- synth --out "$data" --scenes "$scenes" \
    --no-randomization)
fi
left=$(( deadline - $(date +%s) - 120 ))  # 2 min for the last evaluation and checkpoint
if (( left < 600 )); then
  echo "only $left s left before $1: not training" >&2
  exit 1
fi
est=$(( left * 55 / 100 )); ref=$(( left * 17 / 100 )); seg=$(( left - est - ref ))
echo "$(date -Is) training: estimator $est s, refiner $ref s, segmentation $seg s"
"$root/training/scripts/train_default.sh" "$data" "$run" "$est" "$ref" "$seg"
