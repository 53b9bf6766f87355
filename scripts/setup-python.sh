#!/usr/bin/env bash
# Creates the project's virtual environment (.venv) with the trainer and the ONNX Runtime
# library that the Rust side loads (ort, load-dynamic). Idempotent: a complete venv is kept.
set -euo pipefail
# No pip cache: torch and its CUDA libraries are ~6 GB installed; a cached copy would double it.
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv="$root/.venv"
stamp="$venv/.requirements-installed"
if [[ -f "$stamp" ]] && cmp -s "$stamp" "$root/training/requirements.txt"; then
  exit 0
fi
python3 -m venv "$venv"
"$venv/bin/python" -m pip install --quiet --no-cache-dir --upgrade pip
"$venv/bin/python" -m pip install --quiet --no-cache-dir -r "$root/training/requirements.txt"
if [[ -f "$root/training/pyproject.toml" ]]; then
  "$venv/bin/python" -m pip install --quiet --no-cache-dir --no-deps -e "$root/training"
fi
cp "$root/training/requirements.txt" "$stamp"
