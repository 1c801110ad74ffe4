"""The shipcosim Python package end to end: loading, running and recording; bit-equality with
`ship-cosim run` (an SSD and an .ssp archive); scenarios as files and dicts; every error kind
with its message; a panic caught; the GIL released; the FMUs in the wheel working in fmpy; the
local sweep equal to the CLI's CSV; Parquet."""

import json
import subprocess
import threading
import time
from pathlib import Path

import numpy as np
import pandas
import pytest

import shipcosim
import shipcosim.dask

from conftest import ROOT

B6_2 = ROOT / "experiments" / "b6-2"
CLOSED_LOOP = ["ship.psi", "rcs.psi_d", "ship.r", "rcs.u", "rcs.c", "rcs.delta_c", "gear.delta", "rcs.delta_hat", "rcs.d"]


def _cli(*args):
    command = ["cargo", "run", "--quiet", "--release", "--", *map(str, args)]
    done = subprocess.run(command, cwd=ROOT, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return done


def _bits(values):
    return np.asarray(values, dtype=np.float64).view(np.uint64)


def test_load_run_and_record():
    simulation = shipcosim.Simulation.load(B6_2).step(0.1).stop(60.0).record(["ship.psi", "gear.delta"])
    assert simulation.components == ["rcs", "gear", "ship"]
    results = simulation.run()
    assert results.variables == ["ship.psi", "gear.delta"]
    assert len(results) == 601 and results.time.dtype == np.float64
    assert results.time[-1] == 60.0 and results.end_time == 60.0 and results.steps == 600
    psi = results["ship.psi"]
    assert isinstance(psi, np.ndarray) and psi.shape == (601,)
    # The same column object each time: made once, not per access.
    assert results["ship.psi"] is psi
    assert np.degrees(psi[-1]) > 20.0, "the ship has turned towards 30 deg"
    with pytest.raises(KeyError, match="was not recorded"):
        results["ship.u"]
    frame = results.to_pandas()
    assert list(frame.columns) == ["time", "ship.psi", "gear.delta"]
    assert (_bits(frame["ship.psi"]) == _bits(psi)).all()
    # A second run resets the FMUs and gives the same bits.
    again = simulation.run()
    assert (_bits(again["ship.psi"]) == _bits(psi)).all()


def test_b6_2_equals_the_command_line_bit_for_bit(tmp_path):
    cli = tmp_path / "cli.csv"
    _cli("run", B6_2, "--scenario", B6_2 / "scenario.json", "--output", cli)
    results = shipcosim.Simulation.load(B6_2).scenario(B6_2 / "scenario.json").run()
    ours = tmp_path / "python.csv"
    results.to_csv(ours)
    assert ours.read_bytes() == cli.read_bytes()
    # The text as written, converted by Python's correctly rounded parser.
    table = pandas.read_csv(cli, dtype=str)
    for name in results.variables:
        assert (_bits(table[name].astype(np.float64)) == _bits(results[name])).all(), name
    # The metrics are those of the sweep's scoring of the same run.
    recorded = shipcosim.Simulation.load(B6_2).scenario(B6_2 / "scenario.json").record(CLOSED_LOOP).run()
    metrics = recorded.metrics()
    assert metrics["max_abs_c_deg"] == pytest.approx(7.39, abs=0.01)
    assert metrics["overshoot_deg"] == pytest.approx(1.42, abs=0.01)


def test_an_ssp_archive_equals_the_command_line(tmp_path):
    archive = ROOT / "target" / "ssp" / "b6-2.ssp"
    assert archive.is_file(), "cargo xtask ssp packs the experiments"
    cli = tmp_path / "cli.csv"
    _cli("run", archive, "--scenario", B6_2 / "scenario.json", "--output", cli)
    ours = tmp_path / "python.csv"
    shipcosim.Simulation.load(archive).scenario(B6_2 / "scenario.json").run().to_csv(ours)
    assert ours.read_bytes() == cli.read_bytes()


def test_a_scenario_as_a_dict_equals_the_file():
    path = B6_2 / "scenario.json"
    from_file = shipcosim.Simulation.load(B6_2).scenario(path).record(["ship.psi", "rcs.c"]).run()
    as_dict = json.loads(path.read_text())
    from_dict = shipcosim.Simulation.load(B6_2).scenario(as_dict).record(["ship.psi", "rcs.c"]).run()
    assert (_bits(from_file["rcs.c"]) == _bits(from_dict["rcs.c"])).all()
    assert from_file.events == from_dict.events and len(from_file.events) >= 2
    # set() over the system's binding: f1 at 0.3 from t = 20 s, as the scenario does it.
    by_set = (
        shipcosim.Simulation.load(B6_2)
        .set("gear", "f1", 0.3).set("gear", "t1", 20.0).set("gear", "f2", 0.3).set("gear", "t2", 80.0)
        .record(["ship.psi", "rcs.c"]).run()
    )
    assert (_bits(by_set["rcs.c"]) == _bits(from_file["rcs.c"])).all()


def test_every_error_kind_has_its_exception_and_the_engines_message(tmp_path):
    with pytest.raises(shipcosim.SystemStructureError, match="nowhere.ssd"):
        shipcosim.Simulation.load(tmp_path / "nowhere.ssd")
    bad_ssd = tmp_path / "SystemStructure.ssd"
    bad_ssd.write_text((B6_2 / "SystemStructure.ssd").read_text().replace('endConnector="delta_c"', 'endConnector="nope"'))
    with pytest.raises(shipcosim.SystemStructureError, match=r"line \d+.*nope"):
        shipcosim.Simulation.load(bad_ssd)
    scenario = tmp_path / "bad.json"
    scenario.write_text('{"events": [{"time": 1, "model": "gear", "variable": "nope", "action": "override", "value": 1}]}')
    with pytest.raises(shipcosim.ScenarioError, match="nope"):
        shipcosim.Simulation.load(B6_2).scenario(scenario)
    scenario.write_text('{"events": [')
    with pytest.raises(shipcosim.ScenarioError, match=r"bad.json.*line 1"):
        shipcosim.Simulation.load(B6_2).scenario(scenario)
    # The FMU refuses a value at initialisation: its message, with the FMU's name.
    with pytest.raises(shipcosim.FmuError, match="gear"):
        shipcosim.Simulation.load(B6_2).set("gear", "K1", 0.0).stop(10).run()
    # A run that fails part way: the time, and the results up to it.
    failing = {"events": [{"time": 50.0, "model": "rcs", "variable": "k1", "action": "override", "value": -1.0}], "end": 100.0}
    with pytest.raises(shipcosim.FmuError, match=r'FMU "rcs": fmi2SetReal failed at t = 50 s') as caught:
        shipcosim.Simulation.load(B6_2).scenario(failing).record(["ship.psi"]).run()
    partial = caught.value.results
    assert 49.0 <= partial.time[-1] <= 51.0, partial.time[-1]
    # Bad arguments: ValueError and TypeError.
    simulation = shipcosim.Simulation.load(B6_2)
    with pytest.raises(ValueError, match="step size"):
        simulation.step(-0.1)
    with pytest.raises(ValueError, match="no component named \"nope\""):
        simulation.set("nope", "f1", 1.0)
    with pytest.raises(ValueError, match="unknown algorithm"):
        simulation.algorithm("runge-kutta")
    with pytest.raises(TypeError, match="bool, an int, a float or a str"):
        simulation.set("gear", "f1", [1.0])
    with pytest.raises(TypeError, match="list"):
        simulation.record("ship.psi")
    with pytest.raises(ValueError, match="no FMU named"):
        shipcosim.fmu_path("Titanic")
    # The simulation still runs after all that.
    assert simulation.stop(1.0).run().end_time == 1.0


def test_a_panic_is_caught_and_the_interpreter_goes_on():
    with pytest.raises(BaseException, match="deliberate panic") as caught:
        shipcosim._shipcosim._panic_in_engine()
    assert type(caught.value).__name__ == "PanicException"
    assert shipcosim.Simulation.load(B6_2).stop(1.0).run().end_time == 1.0


def _ten_hours():
    return shipcosim.Simulation.load(B6_2).scenario(B6_2 / "scenario.json").stop(36000.0).record(["ship.psi"])


def test_the_gil_is_released_so_two_threads_run_in_parallel():
    simulations = [_ten_hours(), _ten_hours()]
    simulations[0].run()  # warm up the file cache and the allocator
    best = 0.0
    for _ in range(3):
        started = time.perf_counter()
        for simulation in simulations:
            simulation.run()
        serial = time.perf_counter() - started
        threads = [threading.Thread(target=s.run) for s in simulations]
        started = time.perf_counter()
        for thread in threads:
            thread.start()
        for thread in threads:
            thread.join()
        parallel = time.perf_counter() - started
        best = max(best, serial / parallel)
        if best > 1.6:
            break
    assert best > 1.6, f"speed-up with 2 threads: {best:.2f}"


def test_the_fmus_in_the_wheel_work_in_fmpy():
    from fmpy import simulate_fmu

    path = shipcosim.fmu_path("SteeringGear")
    assert Path(path).is_file() and "site-packages" in path
    result = simulate_fmu(path, stop_time=20.0, output_interval=0.1, start_values={"f1": 0.6})
    assert result["time"][-1] == pytest.approx(20.0)
    assert set(shipcosim.fmus()) == {"SteeringGear", "Mariner", "RcsController", "Sensors", "SeaState"}
    assert {"a1-1", "b6-2", "sea-ss5", "b7-calm"} <= set(shipcosim.experiments())
    b6_1 = shipcosim.experiment("b6-1").run("scenario", record=["ship.psi"])
    assert b6_1.end_time == 300.0


def _cli_sweep_table(spec, out):
    _cli("sweep", spec, "--out", out)
    return pandas.read_csv(out / "sweep.csv", keep_default_na=False, dtype=str)


def _assert_same_table(frame, csv_table):
    assert list(frame.columns) == list(csv_table.columns)
    assert len(frame) == len(csv_table)
    for name in frame.columns:
        if name == "run_seconds":
            continue  # wall time
        ours = frame[name]
        theirs = csv_table[name]
        if ours.dtype == np.float64:
            parsed = theirs.replace("", "NaN").astype(np.float64)
            assert (_bits(ours) == _bits(parsed)).all(), name
        else:
            assert [str(v) for v in ours] == list(theirs), name


def test_the_local_sweep_equals_the_command_lines_csv(tmp_path):
    spec = ROOT / "sweeps" / "fault-grid.yaml"
    frame = shipcosim.sweep(spec, jobs=2)
    _assert_same_table(frame, _cli_sweep_table(spec, tmp_path / "cli"))
    # A dict of the same schema, and Parquet through pyarrow.
    import yaml

    as_dict = yaml.safe_load(spec.read_text())
    parquet = tmp_path / "grid.parquet"
    again = shipcosim.sweep(as_dict, base=spec.parent, parquet=parquet)
    back = pandas.read_parquet(parquet)
    for name in frame.columns:
        if name != "run_seconds":
            assert frame[name].equals(again[name]) and again[name].equals(back[name]), name
    with pytest.raises(shipcosim.SweepError, match="nowhere"):
        shipcosim.sweep(tmp_path / "nowhere.yaml")
    with pytest.raises(TypeError):
        shipcosim.sweep(42)


def test_the_python_example_reproduces_b6_2(tmp_path):
    import sys

    out = tmp_path / "b6_2.png"
    done = subprocess.run(
        [sys.executable, str(ROOT / "examples" / "python" / "b6_2.py"), str(out)],
        capture_output=True, text=True,
    )
    assert done.returncode == 0, done.stderr
    assert "overshoot 1.42 deg" in done.stdout and "max |c| 7.39 deg" in done.stdout, done.stdout
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and out.stat().st_size > 20_000


def test_the_package_is_typed():
    package = Path(shipcosim.__file__).parent
    assert (package / "py.typed").is_file() and (package / "_shipcosim.pyi").is_file()
    assert shipcosim.Simulation.load.__doc__ and "system structure" in shipcosim.Simulation.load.__doc__
    assert shipcosim.sweep.__doc__ and shipcosim.dask.sweep.__doc__


def test_the_metrics_of_the_rudder_sensor_check():
    record = CLOSED_LOOP + ["ship.north", "ship.east", "rcs.sensor_fault", "rcs.consistency_sum"]
    experiment = shipcosim.experiment("b7-calm-nw")
    flagged = {}
    for case in ("bias", "offset"):
        results = experiment.simulation(f"b7-1-{case}-c1-plain-check").record(record).run()
        metrics = results.metrics(detection=True)
        assert set(metrics) >= {"rms_heading_error_deg", "sensor_fault_detected", "sensor_fault_time_s"}
        flagged[case] = metrics["sensor_fault_detected"]
    assert flagged == {"bias": 1.0, "offset": 0.0}
