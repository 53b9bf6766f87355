#!/usr/bin/env bash
# Creates the project's virtual environment (.venv). Idempotent: what is installed is kept.
# Usage: setup-python.sh [runtime|full]
#   runtime: the ONNX Runtime library that the Rust side loads (ort, load-dynamic), what the
#            demo, serve, estimate and eval need (scripts/requirements-runtime.txt, ~0.1 GB);
#   full (default): the trainer and its tests too (training/requirements.txt; torch, ~6 GB).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
mode="${1:-full}"
case "$mode" in
  runtime) requirements="$root/scripts/requirements-runtime.txt" ;;
  full) requirements="$root/training/requirements.txt" ;;
  *) echo "setup-python.sh: unknown mode \`$mode\` (runtime or full)" >&2; exit 1 ;;
esac
venv="$root/.venv"
full_stamp="$venv/.requirements-installed"
stamp="$venv/.$mode-installed"
[[ "$mode" == full ]] && stamp="$full_stamp"
installed() { [[ -f "$1" ]] && cmp -s "$1" "$2"; }
# A full venv serves the runtime too: its requirements include the runtime's.
if installed "$stamp" "$requirements" || { [[ "$mode" == runtime ]] && installed "$full_stamp" "$root/training/requirements.txt"; }; then
  exit 0
fi
python3 -m venv "$venv"
# No pip cache: torch and its CUDA libraries are ~6 GB installed; a cached copy would double it.
"$venv/bin/python" -m pip install --quiet --no-cache-dir --upgrade pip
(cd "$(dirname "$requirements")" && "$venv/bin/python" -m pip install --quiet --no-cache-dir -r "$requirements")
if [[ "$mode" == full && -f "$root/training/pyproject.toml" ]]; then
  "$venv/bin/python" -m pip install --quiet --no-cache-dir --no-deps -e "$root/training"
fi
cp "$requirements" "$stamp"
