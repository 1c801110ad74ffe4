"""Our master on an FMU it did not build: the C fixture Conditioner (every variable type, an
Enumeration input switched by item name, an Enumeration parameter bound by an SSV) coupled to
our SteeringGear in tests/data/ssp/foreign, against fmpy running the same FMU with the inputs
our master gave it."""

import subprocess

import numpy as np
from fmpy import read_csv, simulate_fmu

from conftest import ROOT
from test_foreign_fmu import FIXTURE

SYSTEM = ROOT / "tests" / "data" / "ssp" / "foreign"
OUTPUTS = ["conditioner.y", "conditioner.steps", "conditioner.level", "conditioner.above"]
INPUTS = ["conditioner.u", "conditioner.mode"]


def ours(tmp_path):
    out = tmp_path / "ours.csv"
    command = ["cargo", "run", "--quiet", "--release", "--", "run", str(SYSTEM / "SystemStructure.ssd"),
               "--scenario", str(SYSTEM / "scenario.json"), "--algorithm", "jacobi", "--step", "0.1",
               "--output", str(out), "--variables", ",".join(INPUTS + OUTPUTS)]
    subprocess.run(command, cwd=ROOT, check=True, stdout=subprocess.DEVNULL)
    return read_csv(str(out))


def test_the_master_runs_the_foreign_fmu_as_fmpy_does(tmp_path):
    run = ours(tmp_path)
    time = run["time"]
    assert len(time) == 1001 and time[-1] == 100.0
    mode = run["conditioner.mode"]
    # The scenario switched the Enumeration input by item name: invert (2) from t = 30 s, hold
    # (3) from 60 s, pass (1) from 80 s. A row shows the input its step started from.
    assert set(mode[(time > 30.0) & (time <= 60.0)]) == {2}
    assert set(mode[(time > 60.0) & (time <= 80.0)]) == {3}
    assert set(mode[time > 80.5]) == {1}
    y = run["conditioner.y"]
    assert y[300] > 0.1 and y[600] < -0.1, "inverted after 30 s"
    assert np.all(y[601:801] == y[601]), "held from 60 s to 80 s"
    assert np.array_equal(run["conditioner.steps"], np.arange(1001))

    # fmpy on the same FMU, with the master's inputs at the communication points: u (fmpy
    # interpolates linearly between rows, exactly at them) and, at each point, the mode of the
    # step from it (row k of our results shows the mode of the step that ended there), which
    # fmpy holds until the next row; and the SSV's start values.
    step_mode = np.append(mode[1:], mode[-1])
    signals = np.zeros(len(time), dtype=[("time", float), ("u", float), ("mode", np.int32)])
    signals["time"] = time
    signals["u"] = run["conditioner.u"]
    signals["mode"] = step_mode
    assert np.count_nonzero(np.diff(step_mode)) == 3
    theirs = simulate_fmu(str(FIXTURE), start_time=0.0, stop_time=100.0, output_interval=0.1,
                          input=signals, start_values={"T": 1.5, "label": "gear rudder", "response": 1},
                          output=["y", "steps", "level", "above"])
    assert np.allclose(theirs["time"], time, rtol=0, atol=1e-9)
    assert np.max(np.abs(theirs["y"] - y)) <= 1e-12
    assert np.array_equal(theirs["steps"], run["conditioner.steps"])
    assert np.array_equal(theirs["level"], run["conditioner.level"])
    assert np.array_equal(theirs["above"].astype(float), run["conditioner.above"])
    # The run crossed every level of the Enumeration output.
    assert set(run["conditioner.level"]) == {-1.0, 0.0, 1.0}
