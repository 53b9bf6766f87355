#!/usr/bin/env bash
# The README's main job: builds the CLI and runs the table-clearing demo on the built-in
# objects and model (rendered view → DenseFusion → plan → IK → execution → judge), writing
# out/demo/index.html. Extra arguments go to `densegrasp demo`.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
./scripts/setup-python.sh runtime
source scripts/env.sh
cargo run --release --locked -- demo --out out/demo --overwrite "$@"
