#!/usr/bin/env bash
# The README's test command: installs what it needs, then runs every check and test.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
./scripts/setup-python.sh
source scripts/env.sh
# The demo report's browser check (tests/demo_report.rs) needs a headless chromium.
if ! command -v chromium >/dev/null && [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null \
    || echo "chromium not installed: the browser check will be skipped"
fi
cargo fmt --all --check
cargo clippy --workspace --all-targets --locked -- -D warnings
cargo test --workspace --locked
ruff check training tests/interop
ruff format --check training tests/interop
(cd training && python -m pytest -q)
