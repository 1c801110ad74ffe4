#!/usr/bin/env bash
# The whole test suite: formatting, lints, Rust unit and C-ABI tests, packing, and the checks of
# the packed FMUs by fmpy and libcosim. Installs what it needs first (scripts/setup.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh

echo "== the studio's page: the committed build (src/studio/web/dist) is that of its sources"
bash scripts/studio-web.sh --check
echo "== cargo fmt --check"
cargo fmt --all --check
echo "== cargo clippy (warnings are errors)"
cargo clippy --workspace --all-targets --quiet -- -D warnings
echo "== pack the FMUs (release) and the experiments as .ssp archives"
cargo xtask package
cargo xtask ssp
echo "== the Python package shipcosim (a PyO3 workspace of its own): fmt, clippy, wheel into .venv"
cargo fmt --manifest-path python/Cargo.toml --check
CARGO_TARGET_DIR="$PWD/target" PYO3_PYTHON="$PWD/.venv/bin/python" \
  cargo clippy --manifest-path python/Cargo.toml --quiet -- -D warnings
bash scripts/python-wheel.sh
echo "== cargo test"
# The C-ABI tests load the FMU shared libraries, which only `cargo build` writes; the master's
# tests load the packed FMUs.
cargo build --workspace --quiet
cargo test --workspace --quiet
echo "== generated FMI call sequences under valgrind (memcheck)"
bash scripts/fuzz-fmus.sh --valgrind
echo "== the packed FMUs in fmpy and libcosim; the Python package, locally and on Dask"
.venv/bin/python -m pytest -q -p no:cacheprovider tests/python
echo "== the studio in a real browser (Debian's chromium, playwright-core)"
cargo build --release --quiet --bin ship-cosim
bash scripts/studio-browser-test.sh
echo "== the studio's real-time pacing over ten minutes, alone on the machine (log: out/studio/pacing.log)"
# Last and alone: it measures how the studio keeps time, not how busy the other checks keep
# the two cores (with both cores loaded by a build, a point was seen 65 ms late). In release,
# as the binary users run is built.
mkdir -p out/studio
cargo test --release --quiet --test studio_pacing -- --ignored --nocapture 2>&1 | tee out/studio/pacing.log
