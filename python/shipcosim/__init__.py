"""The fault-tolerant ship steering co-simulation kit for Python.

The engine is the kit's Rust co-simulation master (SSP systems, OSP scenarios, Gauss-Seidel
and Jacobi), the same one the ``ship-cosim`` command line runs:

>>> import shipcosim
>>> results = (shipcosim.Simulation.load(shipcosim.experiment("b6-2").system)
...            .scenario(shipcosim.experiment("b6-2").scenarios["scenario"])
...            .record(["ship.psi", "gear.delta"]).run())
>>> results["ship.psi"][-1]  # rad  # doctest: +SKIP

The FMUs (``fmu_path``) and the paper's systems (``experiments``) ship with the package.
Sweeps run locally on the Rust thread pool (``sweep``) or on a Dask cluster
(``shipcosim.dask.sweep``). Every value at the interface is SI (rad, rad/s, m, m/s, s).
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, Mapping, Optional, Union

from ._shipcosim import (
    FmuError,
    Results,
    ScenarioError,
    ShipCosimError,
    SimulationError,
    Simulation,
    SweepError,
    SweepGrid,
    SweepRunner,
    SystemStructureError,
)

__all__ = [
    "Experiment",
    "FmuError",
    "Results",
    "ScenarioError",
    "ShipCosimError",
    "SimulationError",
    "Simulation",
    "SweepError",
    "SystemStructureError",
    "data_dir",
    "experiment",
    "experiments",
    "fmu_path",
    "fmus",
    "grid",
    "sweep",
]

__version__ = "0.1.0"

PathLike = Union[str, "os.PathLike[str]"]

_DATA = Path(__file__).resolve().parent / "data"


def data_dir() -> Path:
    """The folder of the data the package carries: ``target/fmu/*.fmu`` (the packed FMUs)
    and ``experiments/`` (the paper's systems and scenarios, which name the FMUs by the
    relative path ``../../target/fmu/``, as in the repository)."""
    if not _DATA.is_dir():
        raise FileNotFoundError(
            f"{_DATA} is missing: this copy of shipcosim was built without its data "
            "(build the wheel with scripts/python-wheel.sh)"
        )
    return _DATA


def fmus() -> Dict[str, Path]:
    """The packed FMUs that travel with the package, by model identifier."""
    folder = data_dir() / "target" / "fmu"
    return {path.stem: path for path in sorted(folder.glob("*.fmu"))}


def fmu_path(identifier: str) -> str:
    """The packed FMU ``identifier`` (``"SteeringGear"``, ``"Mariner"``, ``"RcsController"``,
    ``"SeaState"`` or ``"Sensors"``), as a path string for any FMI tool, e.g.
    ``fmpy.simulate_fmu(shipcosim.fmu_path("Mariner"), ...)``."""
    known = fmus()
    if identifier not in known:
        raise ValueError(
            f"no FMU named {identifier!r}; the package has {', '.join(known) or 'none'}"
        )
    return str(known[identifier])


@dataclass(frozen=True)
class Experiment:
    """One of the systems of the paper's experiments, with the scenarios that go with it."""

    name: str
    system: Path
    scenarios: Dict[str, Path] = field(default_factory=dict)

    def simulation(self, scenario: Optional[str] = None) -> Simulation:
        """The system loaded, with the named scenario if one is given."""
        simulation = Simulation.load(self.system)
        if scenario is not None:
            if scenario not in self.scenarios:
                raise ValueError(
                    f"experiment {self.name!r} has no scenario {scenario!r}; "
                    f"it has {', '.join(self.scenarios) or 'none'}"
                )
            simulation.scenario(self.scenarios[scenario])
        return simulation

    def run(self, scenario: Optional[str] = None, record: Optional[list] = None) -> Results:
        """Runs the system (with the named scenario, recording ``record`` or every output)."""
        simulation = self.simulation(scenario)
        if record is not None:
            simulation.record(record)
        return simulation.run()


# Scenario folders shared by several systems, by the prefix of the systems' names.
_SHARED_SCENARIOS = {"sea-": ["sea-scenarios", "b7-scenarios"], "b7-calm": ["b7-scenarios"]}


def experiments() -> Dict[str, Experiment]:
    """The paper's systems (and those at sea and of the sensor experiments) that ship with
    the package, by name: each with its ``SystemStructure.ssd`` and its scenarios (the
    folder's own ``scenario.json``, and the shared scenario folders of the sea and B7 runs)."""
    root = data_dir() / "experiments"
    found: Dict[str, Experiment] = {}
    for folder in sorted(p for p in root.iterdir() if (p / "SystemStructure.ssd").is_file()):
        scenarios = {p.stem: p for p in sorted(folder.glob("*.json"))}
        for prefix, shared in _SHARED_SCENARIOS.items():
            if folder.name.startswith(prefix):
                for name in shared:
                    for path in sorted((root / name).glob("*.json")):
                        scenarios.setdefault(path.stem, path)
        found[folder.name] = Experiment(folder.name, folder / "SystemStructure.ssd", scenarios)
    return found


def experiment(name: str) -> Experiment:
    """The experiment ``name`` (see :func:`experiments`)."""
    known = experiments()
    if name not in known:
        raise ValueError(f"no experiment {name!r}; the package has {', '.join(known)}")
    return known[name]


def grid(spec: Union[PathLike, Mapping[str, Any]], base: Optional[PathLike] = None) -> SweepGrid:
    """A sweep's grid from a sweep file (YAML or JSON, its paths relative to the file) or from
    a dict of the same schema (its paths relative to ``base``, default the working folder)."""
    if isinstance(spec, Mapping):
        folder = Path(base) if base is not None else Path.cwd()
        return SweepGrid.from_text(json.dumps(dict(spec)), folder / "<sweep dict>.json")
    if isinstance(spec, (str, os.PathLike)):
        if base is not None:
            raise ValueError("base applies to a dict only: a file's paths are relative to it")
        return SweepGrid.from_file(Path(spec))
    raise TypeError(f"a sweep is a file path or a dict, not {type(spec).__name__}")


def _data_frame(table: Mapping[str, Any]):
    import pandas

    return pandas.DataFrame(table["data"], columns=table["columns"])


def sweep(
    spec: Union[PathLike, Mapping[str, Any]],
    jobs: Optional[int] = None,
    *,
    base: Optional[PathLike] = None,
    parquet: Optional[PathLike] = None,
):
    """Runs a sweep locally on ``jobs`` threads (default: one per core) and returns its rows as
    a ``pandas.DataFrame``, the same table, row for row and bit for bit, as the CSV of
    ``ship-cosim sweep`` on the same file (``run_seconds`` is the wall time, and differs from
    run to run). With ``parquet``, the table is also written there (through pyarrow)."""
    if jobs is not None and (not isinstance(jobs, int) or isinstance(jobs, bool)):
        raise TypeError(f"jobs must be an int, not {type(jobs).__name__}")
    frame = _data_frame(grid(spec, base).run(jobs))
    if parquet is not None:
        frame.to_parquet(parquet, index=False)
    return frame
