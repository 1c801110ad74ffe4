"""Times, side by side in one run, the Python package against the command line and the Dask
sweep against the local one (medians of --repeat runs; the machine is stated by the caller):

- a 10 h run of B6-2 (36,000 s, 360,000 steps of 0.1 s, recording ship.psi and writing the
  CSV): `ship-cosim run` as a whole process, and shipcosim's load + run + to_csv in one
  Python process, in at least 9 interleaved pairs;
- sweeps/fault-grid.yaml (1000 scenarios of 300 s): shipcosim.sweep on 1 and 2 threads, and
  shipcosim.dask.sweep on a LocalCluster of 1 and 2 worker processes (the cluster's start is
  not timed; the workers load the system in the timed run, as they would in a study), in
  --repeat rounds of all four.

    .venv/bin/python scripts/bench_python.py [--repeat 3]
"""

import argparse
import os
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

import shipcosim
import shipcosim.dask

ROOT = Path(__file__).resolve().parents[1]
B6_2 = ROOT / "experiments" / "b6-2"
GRID = ROOT / "sweeps" / "fault-grid.yaml"
CLI = ROOT / "target" / "release" / "ship-cosim"


def median_time(repeat, work):
    times = []
    for _ in range(repeat):
        started = time.perf_counter()
        work()
        times.append(time.perf_counter() - started)
    return statistics.median(times)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    out = Path(tempfile.mkdtemp())
    rows = []

    def cli_run():
        subprocess.run(
            [CLI, "run", B6_2, "--scenario", B6_2 / "scenario.json", "--stop", "36000",
             "--variables", "ship.psi", "--output", out / "cli.csv"],
            check=True, capture_output=True,
        )

    def python_run():
        (shipcosim.Simulation.load(B6_2).scenario(B6_2 / "scenario.json").stop(36000.0)
         .record(["ship.psi"]).run().to_csv(out / "python.csv"))

    # Interleaved pairs, so that both see the same state of the machine; the overhead is the
    # median of the pairs' ratios (this machine's noise between runs is as large as 5 %).
    cli_times, python_times = [], []
    for _ in range(max(args.repeat, 9)):
        cli_times.append(median_time(1, cli_run))
        python_times.append(median_time(1, python_run))
    cli, python = statistics.median(cli_times), statistics.median(python_times)
    ratio = statistics.median(p / c for p, c in zip(python_times, cli_times))
    assert (out / "cli.csv").read_bytes() == (out / "python.csv").read_bytes()
    rows.append(("10 h run of B6-2, `ship-cosim run` (whole process)", cli, ""))
    rows.append(("10 h run of B6-2, shipcosim load + run + to_csv", python,
                 f"{100 * (ratio - 1):+.1f} % against the CLI (median of {len(cli_times)} pairs)"))

    from distributed import Client, LocalCluster

    # Rounds of: the local sweep on 1 and 2 threads, then Dask on 1 and 2 workers, each cluster
    # started (untimed) for its run and closed after it, so that no idle cluster runs beside
    # the local sweep and the four see the same state of the machine.
    local = {1: [], 2: []}
    dask = {1: [], 2: []}
    for _ in range(args.repeat):
        for jobs in (1, 2):
            local[jobs].append(median_time(1, lambda j=jobs: shipcosim.sweep(GRID, jobs=j)))
        for workers in (1, 2):
            with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                              dashboard_address=None) as cluster, Client(cluster) as client:
                client.wait_for_workers(workers)
                dask[workers].append(median_time(1, lambda c=client: shipcosim.dask.sweep(GRID, c, chunk_size=50)))
    for jobs in (1, 2):
        rows.append((f"sweep fault-grid.yaml (1000 x 300 s), shipcosim.sweep, {jobs} thread(s)",
                     statistics.median(local[jobs]), ""))
    for workers in (1, 2):
        ratio = statistics.median(d / l for d, l in zip(dask[workers], local[workers]))
        note = f"{100 * (ratio - 1):+.1f} % per scenario against the local sweep on {workers} thread(s)"
        if workers == 2:
            speedup = statistics.median(a / b for a, b in zip(dask[1], dask[2]))
            note += f"; {speedup:.2f} x faster than 1 worker"
        rows.append((f"sweep fault-grid.yaml, shipcosim.dask.sweep, LocalCluster of {workers} worker(s)",
                     statistics.median(dask[workers]), note))
    print(f"medians of {args.repeat} rounds, {os.cpu_count()} cores")
    print("| run | wall time (s) | against |\n|---|---|---|")
    for name, seconds, note in rows:
        print(f"| {name} | {seconds:.3f} | {note} |")


if __name__ == "__main__":
    main()
