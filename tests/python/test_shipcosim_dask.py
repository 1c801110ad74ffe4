"""shipcosim.dask on a LocalCluster of 2 worker processes: the rows equal the local sweep's bit
for bit, whether the FMUs travel as bytes or sit on a shared path, and a worker killed by its
pid in the middle of a 1000-scenario sweep loses and duplicates nothing."""

import os
import signal
import threading
import time

import numpy as np
import pytest

import shipcosim
import shipcosim.dask

from conftest import ROOT

distributed = pytest.importorskip("distributed")

FAULT_GRID = ROOT / "sweeps" / "fault-grid.yaml"


def _bits(values):
    return np.asarray(values, dtype=np.float64).view(np.uint64)


def _assert_equal_but_time(a, b):
    assert list(a.columns) == list(b.columns)
    assert len(a) == len(b)
    for name in a.columns:
        if name == "run_seconds":
            continue
        if a[name].dtype == np.float64:
            assert (_bits(a[name]) == _bits(b[name])).all(), name
        else:
            assert a[name].tolist() == b[name].tolist(), name


@pytest.fixture(scope="module")
def local():
    return shipcosim.sweep(FAULT_GRID, jobs=2)


@pytest.fixture
def client():
    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    )
    with distributed.Client(cluster) as client:
        yield client
    cluster.close()


def _small(tmp_path):
    """The fault grid cut to 2 x 2 x 2 x 3 = 24 scenarios, as a dict."""
    import yaml

    spec = yaml.safe_load(FAULT_GRID.read_text())
    for axis in spec["axes"]:
        if "values" in axis:
            axis["values"] = axis["values"][:2]
        if "levels" in axis and len(axis["levels"]) > 3:
            axis["levels"] = axis["levels"][:3]
    return spec


def test_dask_on_two_worker_processes_equals_the_local_sweep(client, local):
    pids = set(client.run(os.getpid).values())
    assert len(pids) == 2 and os.getpid() not in pids, "two worker processes"
    frame = shipcosim.dask.sweep(FAULT_GRID, client, chunk_size=40)
    _assert_equal_but_time(frame, local)


def test_the_fmus_can_come_from_a_shared_path_too(client, tmp_path):
    spec = _small(tmp_path)
    base = FAULT_GRID.parent
    expected = shipcosim.sweep(spec, base=base)
    # Several sweeps on one client: each scatters its own files and settings.
    for files in ("shared", "bytes", "bytes", "shared"):
        frame = shipcosim.dask.sweep(spec, client, chunk_size=5, base=base, files=files)
        _assert_equal_but_time(frame, expected)
    with pytest.raises(ValueError, match="chunk_size"):
        shipcosim.dask.sweep(spec, client, chunk_size=0, base=base)


def test_a_killed_worker_loses_and_duplicates_no_row(client, local):
    assert len(local) == 1000
    before = set(client.run(os.getpid).values())
    outcome = {}

    def run():
        try:
            outcome["frame"] = shipcosim.dask.sweep(FAULT_GRID, client, chunk_size=25)
        except BaseException as error:  # reported below
            outcome["error"] = error

    sweeper = threading.Thread(target=run)
    sweeper.start()
    # Wait until the workers are busy with the sweep, then kill one of them.
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and not any(client.processing().values()):
        time.sleep(0.05)
    time.sleep(1.0)
    assert sweeper.is_alive(), "the sweep ended before a worker could be killed"
    victim = sorted(before)[0]
    os.kill(victim, signal.SIGKILL)
    sweeper.join(timeout=600)
    assert not sweeper.is_alive()
    assert "error" not in outcome, outcome.get("error")
    frame = outcome["frame"]
    assert frame["scenario"].tolist() == list(range(1000)), "every row exactly once, in order"
    _assert_equal_but_time(frame, local)
    after = set(client.run(os.getpid).values())
    assert victim not in after and len(after) == 2, "the nanny started a new worker"
