# Sourced by the training scripts: `phase STAGE BUDGET [FLAGS]` trains one stage for BUDGET
# seconds, resuming from RUN/STAGE_last.pt when it exists, else starting a fresh run from
# $config and $data with the flags in the array `fresh` (a resumed run keeps its
# checkpoint's config). Needs $train, $run, $config, $data and `fresh` set.
phase() {
  local stage=$1 budget=$2
  shift 2
  if [[ -f "$run/${stage}_last.pt" ]]; then
    "$train" train --stage "$stage" --resume "$run/${stage}_last.pt" --run-dir "$run" \
      --time-budget "$budget" "$@"
  else
    "$train" train --stage "$stage" --config "$config" --data "$data" --run-dir "$run" \
      --time-budget "$budget" "$@" "${fresh[@]}"
  fi
}
