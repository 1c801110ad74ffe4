"""The foreign fixture Conditioner (tests/foreign-fmu: C against the FMI 2.0 headers, packed by
`cargo xtask package` as target/fixtures/Conditioner.fmu): fmpy validates it, and `fmpy
simulate` with an input file gives exactly the outputs of its equations, computed here."""

import csv
import ctypes
import math
import os
import re
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

from conftest import FMU_DIR

FIXTURE_DIR = Path(os.environ.get("FIXTURE_DIR", FMU_DIR.parent / "fixtures"))
FIXTURE = FIXTURE_DIR / "Conditioner.fmu"

# The input signal: u piecewise linear over segments of 1 or 2 s with values in eighths, so
# that fmpy's interpolation on the 0.5 s grid is exact; mode switches at grid points.
INPUT_ROWS = [
    # time, u (rad), mode (1 pass, 2 invert, 3 hold)
    (0.0, 0.0, 1),
    (2.0, 0.25, 1),
    (4.0, 0.25, 2),
    (6.0, -0.125, 2),
    (7.0, -0.125, 3),
    (8.0, -0.125, 1),
    (10.0, 0.5, 1),
]
STEP = 0.5
STOP = 10.0

FMI2_FUNCTIONS = """
fmi2GetTypesPlatform fmi2GetVersion fmi2SetDebugLogging fmi2Instantiate fmi2FreeInstance
fmi2SetupExperiment fmi2EnterInitializationMode fmi2ExitInitializationMode fmi2Terminate
fmi2Reset fmi2GetReal fmi2GetInteger fmi2GetBoolean fmi2GetString fmi2SetReal fmi2SetInteger
fmi2SetBoolean fmi2SetString fmi2GetFMUstate fmi2SetFMUstate fmi2FreeFMUstate
fmi2SerializedFMUstateSize fmi2SerializeFMUstate fmi2DeSerializeFMUstate
fmi2GetDirectionalDerivative fmi2EnterEventMode fmi2NewDiscreteStates
fmi2EnterContinuousTimeMode fmi2CompletedIntegratorStep fmi2SetTime fmi2SetContinuousStates
fmi2GetDerivatives fmi2GetEventIndicators fmi2GetContinuousStates
fmi2GetNominalsOfContinuousStates fmi2SetRealInputDerivatives fmi2GetRealOutputDerivatives
fmi2DoStep fmi2CancelStep fmi2GetStatus fmi2GetRealStatus fmi2GetIntegerStatus
fmi2GetBooleanStatus fmi2GetStringStatus
""".split()


@pytest.fixture(scope="module")
def fixture():
    if not FIXTURE.is_file():
        raise RuntimeError(f"no {FIXTURE}: run `cargo xtask package` first")
    return FIXTURE


def _root(fmu):
    with zipfile.ZipFile(fmu) as archive:
        return ET.fromstring(archive.read("modelDescription.xml"))


def test_fmpy_validate_reports_no_problem(fixture):
    assert validate_fmu(str(fixture)) == []
    run = subprocess.run([sys.executable, "-m", "fmpy", "validate", str(fixture)],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "No problems found" in run.stdout


def test_the_description_has_what_it_is_a_fixture_for(fixture):
    root = _root(fixture)
    variables = root.find("ModelVariables").findall("ScalarVariable")
    kinds = {next(iter(v)).tag for v in variables}
    assert kinds == {"Real", "Integer", "Boolean", "String", "Enumeration"}
    by_name = {v.get("name"): v for v in variables}
    enum = lambda name: by_name[name].find("Enumeration")  # noqa: E731
    assert by_name["mode"].get("causality") == "input" and enum("mode") is not None
    assert by_name["response"].get("causality") == "parameter" and enum("response") is not None
    assert by_name["level"].get("causality") == "output" and enum("level") is not None
    # The alias shares y's Real value reference and has no optional attributes.
    alias = by_name["rudder_conditioned"]
    assert alias.get("valueReference") == by_name["y"].get("valueReference")
    assert all(alias.get(a) is None for a in ("causality", "variability", "initial", "description"))
    assert by_name["der_y"].find("Real").get("derivative") == "5"
    assert by_name["y"].find("Annotations/Tool") is not None
    assert root.find("VendorAnnotations/Tool") is not None
    assert root.find("LogCategories") is None
    offsets = [d.get("offset") for d in root.iter("DisplayUnit") if d.get("offset")]
    assert offsets == ["-273.15"]
    # Rules fmpy does not check: value references unique per kind (Integer and Enumeration
    # share one space) except for the alias, no initial on inputs, enumeration starts are items.
    items = {t.get("name"): {int(i.get("value")) for i in t.iter("Item")}
             for t in root.find("TypeDefinitions") if t.find("Enumeration") is not None}
    seen = {}
    for v in variables:
        element = next(iter(v))
        space = "Integer" if element.tag == "Enumeration" else element.tag
        key = (space, int(v.get("valueReference")))
        if v.get("name") != "rudder_conditioned":
            assert key not in seen, f"{key} used by {seen.get(key)} and {v.get('name')}"
        seen[key] = v.get("name")
        if v.get("causality") == "input":
            assert v.get("initial") is None
        if element.tag == "Enumeration" and element.get("start") is not None:
            assert int(element.get("start")) in items[element.get("declaredType")]


def test_every_fmi2_function_is_exported(fixture, tmp_path):
    identifier = read_model_description(str(fixture)).coSimulation.modelIdentifier
    with zipfile.ZipFile(fixture) as archive:
        library = Path(archive.extract(f"binaries/linux64/{identifier}.so", tmp_path))
    loaded = ctypes.CDLL(str(library))
    missing = [name for name in FMI2_FUNCTIONS if not hasattr(loaded, name)]
    assert len(FMI2_FUNCTIONS) == 44 and missing == []


# --- The equations of conditioner.c, computed here ---------------------------------------

def input_at(time):
    """u and mode as fmpy applies them at `time`: u interpolated the way fmpy does (weights
    w0 = (t1 - t) / (t1 - t0), w1 = 1 - w0), mode the value of the last row at or before."""
    times = [row[0] for row in INPUT_ROWS]
    if time <= times[0]:
        u = INPUT_ROWS[0][1]
    elif time >= times[-1]:
        u = INPUT_ROWS[-1][1]
    else:
        i1 = next(i for i, t in enumerate(times) if t >= time)
        (t0, v0, _), (t1, v1, _) = INPUT_ROWS[i1 - 1], INPUT_ROWS[i1]
        w0 = (t1 - time) / (t1 - t0)
        w1 = 1 - w0
        u = w0 * v0 + w1 * v1
    mode = [row[2] for row in INPUT_ROWS if row[0] <= time or math.isclose(row[0], time)][-1]
    return u, mode


def expected(T, threshold, response, y0):
    """Rows (time, y, steps, level, above) of the fixture's dynamic on the 0.5 s grid."""
    def outputs(time, y, steps):
        level = 1 if y > threshold else (-1 if y < -threshold else 0)
        return (time, y, steps, level, y > threshold)

    rows = [outputs(0.0, y0, 0)]
    y, steps, time = y0, 0, 0.0
    n = 0
    while not (time > STOP or math.isclose(time, STOP)):
        following = (n + 1) * STEP
        h = following - time
        u, mode = input_at(time)
        if mode != 3:
            target = -u if mode == 2 else u
            if response == 2:
                y = target
            else:
                a = 1.0 - math.exp(-h / T)
                y = y + a * (target - y)
        steps += 1
        n += 1
        time = following
        rows.append(outputs(time, y, steps))
    return rows


def fmpy_simulate(fixture, tmp_path, start_values, prefix=(), env=None):
    inputs = tmp_path / "input.csv"
    with open(inputs, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["time", "u", "mode"])
        writer.writerows(INPUT_ROWS)
    output = tmp_path / "output.csv"
    command = [*prefix, sys.executable, "-m", "fmpy", "simulate", str(fixture), "--output-interval", str(STEP),
               "--stop-time", str(STOP), "--input-file", str(inputs), "--output-file", str(output)]
    if start_values:
        command += ["--start-values"] + [str(x) for pair in start_values.items() for x in pair]
    run = subprocess.run(command, capture_output=True, text=True, env=env)
    assert run.returncode == 0, run.stdout + run.stderr
    with open(output, newline="") as f:
        return list(csv.DictReader(f))


@pytest.mark.parametrize(
    ("start_values", "T", "threshold", "response", "y0"),
    [
        ({}, 2.0, 0.1, 1, 0.0),
        ({"T": 1.5, "threshold": 0.05, "y": -0.2}, 1.5, 0.05, 1, -0.2),
        ({"response": 2, "threshold": 0.2}, 2.0, 0.2, 2, 0.0),
    ],
    ids=["defaults", "lag-from-minus-0.2", "instant"],
)
def test_fmpy_simulate_gives_exactly_the_equations_outputs(fixture, tmp_path, start_values, T, threshold,
                                                          response, y0):
    rows = fmpy_simulate(fixture, tmp_path, start_values)
    reference = expected(T, threshold, response, y0)
    assert len(rows) == len(reference) == 21
    assert list(rows[0]) == ["time", "y", "steps", "level", "above"]
    for row, (time, y, steps, level, above) in zip(rows, reference):
        at = f"t = {time}"
        assert float(row["time"]) == time, at
        assert float(row["y"]) == y, f"{at}: y = {row['y']}, expected {y!r}"
        assert int(row["steps"]) == steps, at
        assert int(row["level"]) == level, at
        assert row["above"] == str(above), at
    # The run passes through every item of level and both values of above.
    assert {int(r["level"]) for r in rows} >= ({-1, 0, 1} if response == 1 and y0 < 0 else {0, 1})


def test_locals_alias_and_derivative_through_the_api(fixture):
    result = simulate_fmu(str(fixture), stop_time=STOP, output_interval=STEP,
                          input=_structured_input(),
                          output=["y", "rudder_conditioned", "der_y", "mode", "level"])
    reference = expected(2.0, 0.1, 1, 0.0)
    for i, (time, y, _, level, _) in enumerate(reference):
        assert result["y"][i] == y and result["rudder_conditioned"][i] == y
        assert result["level"][i] == level
        # fmpy samples after a step, before it sets the inputs of the next one: the FMU still
        # holds the inputs of the step that ended.
        u, mode = input_at(reference[max(i - 1, 0)][0])
        assert result["mode"][i] == mode
        target = -u if mode == 2 else u
        der = 0.0 if mode == 3 else (target - y) / 2.0
        assert result["der_y"][i] == der, f"t = {time}"


def _structured_input():
    return np.array(INPUT_ROWS, dtype=[("time", np.float64), ("u", np.float64), ("mode", np.int32)])


def _slave(fixture, tmp_path):
    description = read_model_description(str(fixture))
    unzipped = extract(str(fixture), unzipdir=str(tmp_path / "unzipped"))
    slave = FMU2Slave(guid=description.guid, unzipDirectory=unzipped,
                      modelIdentifier=description.coSimulation.modelIdentifier, instanceName="c1")
    slave.instantiate(loggingOn=False)
    return description, slave


def test_strings_enumerations_states_and_refusals_through_the_c_interface(fixture, tmp_path):
    description, slave = _slave(fixture, tmp_path)
    vr = {v.name: v.valueReference for v in description.modelVariables}
    try:
        # Get before initialisation is an illegal call sequence.
        with pytest.raises(FMICallException):
            slave.getReal([vr["y"]])
        slave.setupExperiment(startTime=0.0)
        slave.setString([vr["label"]], ["port rudder"])
        slave.setInteger([vr["response"]], [2])
        slave.enterInitializationMode()
        slave.setReal([vr["u"]], [0.25])
        slave.exitInitializationMode()
        assert slave.getString([vr["label"], vr["tag"]]) == [b"port rudder", b"port rudder"]
        # Fixed parameters are refused after initialisation, inputs are not.
        with pytest.raises(FMICallException):
            slave.setInteger([vr["response"]], [1])
        with pytest.raises(FMICallException):
            slave.setString([vr["label"]], ["late"])
        # An enumeration value that names no item is refused and changes nothing.
        with pytest.raises(FMICallException):
            slave.setInteger([vr["mode"]], [4])
        assert slave.getInteger([vr["mode"]]) == [1]
        slave.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.5)
        assert slave.getReal([vr["y"]]) == [0.25]
        slave.setInteger([vr["mode"]], [2])  # invert
        state = slave.getFMUstate()
        serialized = slave.serializeFMUstate(state)
        slave.doStep(currentCommunicationPoint=0.5, communicationStepSize=0.5)
        assert slave.getReal([vr["y"]]) == [-0.25]
        assert slave.getInteger([vr["steps"], vr["level"]]) == [2, -1]
        assert slave.getBoolean([vr["above"]]) == [False]
        # Back to the saved state, then through its serialised form.
        slave.setFMUstate(state)
        assert slave.getReal([vr["y"]]) == [0.25] and slave.getInteger([vr["steps"]]) == [1]
        slave.doStep(currentCommunicationPoint=0.5, communicationStepSize=0.5)
        restored = slave.deSerializeFMUstate(serialized)
        slave.setFMUstate(restored)
        assert slave.getInteger([vr["steps"], vr["mode"]]) == [1, 2]
        assert slave.getString([vr["tag"]]) == [b"port rudder"]
        slave.freeFMUstate(state)
        slave.freeFMUstate(restored)
        # A step that does not start at the FMU's time is refused.
        with pytest.raises(FMICallException):
            slave.doStep(currentCommunicationPoint=3.0, communicationStepSize=0.5)
        # Model Exchange calls are refused with fmi2Error (3).
        set_time = slave.dll.fmi2SetTime
        set_time.argtypes, set_time.restype = [ctypes.c_void_p, ctypes.c_double], ctypes.c_int
        assert set_time(slave.component, 1.0) == 3
        slave.terminate()
        with pytest.raises(FMICallException):
            slave.doStep(currentCommunicationPoint=0.5, communicationStepSize=0.5)
        # Reset brings the start values back.
        slave.reset()
        slave.setupExperiment(startTime=0.0)
        slave.enterInitializationMode()
        slave.exitInitializationMode()
        assert slave.getString([vr["tag"]]) == [b"rudder"]
        assert slave.getInteger([vr["response"], vr["steps"]]) == [1, 0]
        slave.terminate()
    finally:
        slave.freeInstance()


def test_valgrind_finds_no_error_in_the_fixture_during_an_fmpy_simulate(fixture, tmp_path):
    """Memcheck over a whole `fmpy simulate` (with FMU states saved by nobody, strings set):
    CPython and numpy have reports of their own, so only the records with a frame in the
    fixture count, and there must be none."""
    valgrind = shutil.which("valgrind")
    if valgrind is None:
        raise RuntimeError("valgrind is missing: run scripts/setup.sh")
    log = tmp_path / "valgrind.log"
    env = dict(os.environ, PYTHONMALLOC="malloc")
    # --keep-debuginfo: fmpy unloads the library before the leak check, whose stacks would
    # then show ??? instead of the fixture's functions.
    prefix = [valgrind, "-v", f"--log-file={log}", "--keep-debuginfo=yes", "--leak-check=full",
              "--show-leak-kinds=definite,indirect"]
    rows = fmpy_simulate(fixture, tmp_path, {"T": 1.5, "label": "port"}, prefix=prefix, env=env)
    assert [float(r["y"]) for r in rows] == [e[1] for e in expected(1.5, 0.1, 1, 0.0)]
    text = log.read_text()
    # The fixture ran under Memcheck: its library was read.
    assert re.search(r"Reading syms from .*/Conditioner\.so", text), "the FMU was not loaded under valgrind"
    assert "ERROR SUMMARY" in text
    # Memcheck's records are its "==pid==" lines, one record per blank "==pid== " line.
    memcheck = "\n".join(line for line in text.splitlines() if line.startswith("=="))
    records = re.split(r"^==\d+== $", memcheck, flags=re.MULTILINE)
    ours = [r for r in records if "Conditioner.so" in r]
    assert ours == [], "\n".join(ours)
