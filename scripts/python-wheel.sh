#!/usr/bin/env bash
# Builds the shipcosim wheel (abi3, CPython >= 3.9) with the packed FMUs and the experiments'
# systems inside, and installs it into .venv. Needs the FMUs packed first (cargo xtask
# package) and the .venv of scripts/setup.sh, which pins maturin.
#   bash scripts/python-wheel.sh      -> target/wheels/shipcosim-*.whl, installed in .venv
set -euo pipefail
cd "$(dirname "$0")/.."
data=python/shipcosim/data
rm -rf "$data"
mkdir -p "$data/target/fmu"
for fmu in SteeringGear Mariner RcsController Sensors SeaState; do
  test -f "target/fmu/$fmu.fmu" || { echo "python-wheel: target/fmu/$fmu.fmu is missing: run cargo xtask package"; exit 1; }
  cp "target/fmu/$fmu.fmu" "$data/target/fmu/"
done
# The systems name their FMUs as ../../target/fmu/<Id>.fmu: the same layout under data/.
cp -r experiments "$data/experiments"
rm -f target/wheels/shipcosim-*.whl
# The engine's crates are built once, in the build folder of the workspace above.
export CARGO_TARGET_DIR="$PWD/target"
.venv/bin/maturin build --release --quiet --manifest-path python/Cargo.toml \
  --interpreter .venv/bin/python --out target/wheels
wheel=$(ls target/wheels/shipcosim-*.whl)
.venv/bin/pip install --quiet --disable-pip-version-check --force-reinstall --no-deps "$wheel"
echo "python-wheel: installed $wheel"
