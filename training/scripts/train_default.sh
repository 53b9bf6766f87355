#!/usr/bin/env bash
# Trains the built-in model's networks in three time-boxed phases, each resuming from the
# last checkpoint when there is one: the estimator (the reference schedule may start the
# refiner by itself), the refiner (started now if the schedule has not started it), and the
# segmentation network.
# Usage: train_default.sh [DATA] [RUN_DIR] [ESTIMATOR_S] [REFINER_S] [SEG_S] [--set KEY=VALUE ...]
# (the --set overrides apply to fresh runs only; a resumed run keeps its checkpoint's config)
# MODEL_CONFIG picks the config of a fresh run (default: training/configs/fast-model.yaml,
# the built-in model's).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
train="$root/.venv/bin/densegrasp-train"
data="${1:-$root/data/synth}"
run="${2:-$root/runs/default}"
budgets=("${3:-2400}" "${4:-600}" "${5:-900}")
shift $(( $# < 5 ? $# : 5 ))
config="${MODEL_CONFIG:-$root/training/configs/fast-model.yaml}"

# shellcheck source=training/scripts/phase.sh
source "$root/training/scripts/phase.sh"
fresh=("$@")
echo "$(date -Is) estimator phase (${budgets[0]} s)"
phase pose "${budgets[0]}"
echo "$(date -Is) refiner phase (${budgets[1]} s)"
phase pose "${budgets[1]}" --start-refiner
echo "$(date -Is) segmentation phase (${budgets[2]} s)"
phase segmentation "${budgets[2]}"
echo "$(date -Is) done"
