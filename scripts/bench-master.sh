#!/usr/bin/env bash
# Benchmark: the coupled RCS through our master, libcosim and fmpy.ssp, side by side.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cargo xtask package
cargo xtask ssp
cargo build --release --quiet --bin ship-cosim
.venv/bin/python scripts/bench_master.py target/release/ship-cosim "$@"
