#!/usr/bin/env bash
# The main job: build and pack the FMUs, then run the paper's experiments into out/:
#  - out/experiments/: Fig. 8, A1-1, B6-1, B6-2 and B6-3 through the three FMUs coupled by the
#    Rust master (SSPs and scenarios in experiments/): CSVs, plots, metrics, report.html; and
#    the 24 runs at sea (sea states 3, 5 and 6 and a course change, five FMUs) in
#    out/experiments/sea/, with sea-metrics.md; and the 50 sensor and wave-filter runs B7-1 to
#    B7-4 in out/experiments/b7/, with b7-metrics.md and the figure cannot-tell-apart.png;
#  - out/python/b6_2.png: B6-2 run from Python (examples/python/b6_2.py, the shipcosim wheel);
#  - out/fig8/: the actuator experiment of Fig. 8, run by fmpy on the packed SteeringGear FMU;
#  - out/manoeuvres/: IMO turning circles and 20/20 zig-zag of the Mariner FMU;
#  - out/identification/: the ANFIS identifier trained from the checked-in data, Figs. 3-6;
#  - out/sweep/: the fault-tolerance study sweeps/fault-grid.yaml (1000 scenarios, all cores):
#    sweep.csv and the heat map of the command's total variation over the K1 and K2 faults,
#    with its table (heatmap-command_total_variation_deg.md);
#  - out/sea-states/: the Monte Carlo at sea sweeps/sea-states.yaml (2400 scenarios, all
#    cores): sweep.csv and the heat maps of the RMS heading error and max |c| over Hs and the
#    wave direction, by the mean and the 95th percentile over the seeds;
#  - out/sea-residual/: what the two residual schemes read at sea (sweeps/sea-residual.yaml);
#  - out/wave-filter/: the wave filter over seeds, sea states and tunings (sweeps/wave-filter.yaml);
#  - out/detection/: the rudder sensor check over 100 seeds at sea (sweeps/detection.yaml).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cargo xtask package
# The Python package, with the FMUs and the systems inside, into .venv; its example plots B6-2.
bash scripts/python-wheel.sh
mkdir -p out/python
.venv/bin/python examples/python/b6_2.py out/python/b6_2.png

out=out/fig8
mkdir -p "$out"
.venv/bin/fmpy simulate target/fmu/SteeringGear.fmu \
  --output-interval 0.1 --stop-time 300 \
  --input-file tests/data/SteeringGear/fig8_input.csv \
  --start-values f1 0.6 t1 100 f2 0.3 t2 200 \
  --output-file "$out/fig8.csv"
cargo xtask plot-fig8 "$out/fig8.csv" "$out/fig8.png"

cargo xtask manoeuvres --out out/manoeuvres

cargo run --quiet --release -- anfis train --out out/identification --figures out/identification

cargo run --quiet --release -- experiments --out out/experiments
cargo run --quiet --release -- sweep sweeps/fault-grid.yaml --out out/sweep
cargo run --quiet --release -- sweep sweeps/sea-states.yaml --out out/sea-states
cargo run --quiet --release -- sweep sweeps/sea-residual.yaml --out out/sea-residual
cargo run --quiet --release -- sweep sweeps/wave-filter.yaml --out out/wave-filter
cargo run --quiet --release -- sweep sweeps/detection.yaml --out out/detection
echo "main: results in out/"
