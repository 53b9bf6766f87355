#!/usr/bin/env bash
# Trains models/ycb-scans' networks on a dataset of the real objects' scans, warm-started from
# the built-in model's networks (the k-th object's weights start the k-th real object's), in
# two processes of one thread each: the segmentation network, and the pose networks (the
# estimator, then the refiner with the estimator frozen). Each phase resumes from its last
# checkpoint when there is one, so rerunning continues the training.
# Usage: train_ycb_scans.sh DATA RUN_DIR ESTIMATOR_S REFINER_S SEG_S
#   e.g. train_ycb_scans.sh data/ycb-scans runs/ycb-scans 2400 1200 3600
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
train="$root/.venv/bin/densegrasp-train"
data="$1" run="$2" estimator_s="$3" refiner_s="$4" seg_s="$5"
config="$root/training/configs/ycb-scans.yaml"
start="$run/default-import"
mkdir -p "$run"
if [[ ! -f "$start/pose.pt" || ! -f "$start/segmentation.pt" ]]; then
  echo "$(date -Is) reading models/default back into checkpoints"
  "$train" import-model --model "$root/models/default" --out "$start"
fi

# shellcheck source=training/scripts/phase.sh
source "$root/training/scripts/phase.sh"
phase_from() {  # STAGE BUDGET [FLAGS]: a fresh run starts from the imported networks
  fresh=(--init-from "$start/$1.pt" --init-objects-in-order
         --set threads=1 --set train.lr=1e-4 --set train.w=0.0045)
  phase "$@"
}
echo "$(date -Is) segmentation (${seg_s} s) and estimator (${estimator_s} s)"
phase_from segmentation "$seg_s" > "$run/segmentation.log" 2>&1 &
seg=$!
phase_from pose "$estimator_s"
echo "$(date -Is) refiner (${refiner_s} s)"
phase_from pose "$refiner_s" --start-refiner
wait "$seg"
echo "$(date -Is) done"
