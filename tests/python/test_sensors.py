"""The Sensors FMU in fmpy and libcosim, exactly: with its defaults (error-free, 10 Hz, stepped at
0.1 s) its measured heading is psi + psi_wave bit for bit (psi itself in calm water), its yaw
rate r + r_wave, delta_m passes delta through, and the model description declares the direct
feedthrough. test_fmus.py checks it against its packed
reference within a tolerance, like every FMU; here the tolerance is zero."""

import zipfile

import numpy as np
from fmpy import read_model_description, simulate_fmu
from fmpy.util import read_csv

from conftest import FMU_DIR, LS_REF

SENSORS = FMU_DIR / "Sensors.fmu"
CASE = LS_REF + "b6_2_waves/"


def _reference_input(scratch):
    path = scratch / "input.csv"
    with zipfile.ZipFile(SENSORS) as archive:
        path.write_bytes(archive.read(CASE + "input.csv"))
    return read_csv(str(path))


def _expected(inputs):
    """The measurements of ideal sensors for each row of inputs."""
    psi, wave = inputs["psi"], inputs["psi_wave"]
    r, wave_rate = inputs["r"], inputs["r_wave"]
    return np.where(wave == 0.0, psi, psi + wave), np.where(wave_rate == 0.0, r, r + wave_rate), inputs["delta"]


def _same_bits(a, b):
    return np.asarray(a, dtype=np.float64).view(np.uint64) == np.asarray(b, dtype=np.float64).view(np.uint64)


def test_the_outputs_depend_directly_on_the_inputs():
    description = read_model_description(str(SENSORS))
    dependencies = {o.variable.name: sorted(d.name for d in o.dependencies) for o in description.outputs}
    assert dependencies == {"psi_m": ["psi", "psi_wave"], "r_m": ["r", "r_wave"], "delta_m": ["delta"]}


def test_fmpy_measures_the_reference_motion_exactly(scratch):
    inputs = _reference_input(scratch)
    result = simulate_fmu(str(SENSORS), input=inputs, output_interval=0.1, stop_time=300.0)
    # The input has a row every 0.1 s up to 299.9 s; fmpy reads the outputs after each step,
    # before it sets the next inputs: the row at t_(k+1) measures the inputs of t_k.
    assert len(result) == len(inputs) + 1
    psi_m, r_m, delta_m = _expected(inputs)
    assert _same_bits(result["psi_m"][1:], psi_m).all()
    assert _same_bits(result["r_m"][1:], r_m).all()
    assert _same_bits(result["delta_m"][1:], delta_m).all()
    calm = inputs["time"] < 100.0
    assert calm.sum() == 1000 and (inputs["psi_wave"][calm] == 0.0).all()
    assert _same_bits(result["psi_m"][1:][calm], inputs["psi"][calm]).all()
    # Where the waves are, the measured heading is not the true one.
    assert (result["psi_m"][1:][~calm] != inputs["psi"][~calm]).all()
    assert (result["r_m"][1:][~calm] != inputs["r"][~calm]).all()


def test_libcosim_measures_the_reference_motion_exactly(scratch):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    inputs = _reference_input(scratch)
    by_name = {v.name: v for v in read_model_description(str(SENSORS)).modelVariables}
    execution = CosimExecution.from_step_size(step_size=100_000_000)
    slave = execution.add_local_slave(CosimLocalSlave(fmu_path=str(SENSORS), instance_name="sensors"))
    manipulator = CosimManipulator.create_override()
    assert execution.add_manipulator(manipulator)
    observer = CosimObserver.create_last_value()
    assert execution.add_observer(observer)
    names = ["psi", "r", "delta", "psi_wave", "r_wave"]
    outputs = [by_name[n].valueReference for n in ["psi_m", "r_m", "delta_m"]]
    expected = np.column_stack(_expected(inputs))
    rows = 1500
    measured = []
    for k in range(rows):
        for name in names:
            assert manipulator.slave_real_values(slave, [by_name[name].valueReference], [float(inputs[name][k])])
        assert execution.step()
        measured.append(observer.last_real_values(slave, outputs))
    assert _same_bits(np.array(measured), expected[:rows]).all()
