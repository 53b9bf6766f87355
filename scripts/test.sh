#!/usr/bin/env bash
# The README's test command: installs what it needs, then runs every check and test.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
./scripts/setup-python.sh
source scripts/env.sh
cargo fmt --all --check
cargo clippy --workspace --all-targets --locked -- -D warnings
cargo test --workspace --locked
ruff check training tests/interop
ruff format --check training tests/interop
(cd training && python -m pytest -q)
