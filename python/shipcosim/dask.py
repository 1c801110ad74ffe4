"""Sweeps on a Dask cluster (``dask.distributed``).

:func:`sweep` splits the scenarios of a grid into chunks and submits them to a
``dask.distributed.Client``. Each worker loads the system once (a cache in the worker
process, keyed by the digest of the system's files and of the grid) and resets it between
scenarios, as the local sweep does, so that the rows are those of :func:`shipcosim.sweep`,
bit for bit. Each scenario is identified by its index and by the SHA-256 of what it is (the
system's digest and the scenario's settings): a chunk that Dask runs again after a worker
died yields the same rows, and the gathering keeps exactly one row per scenario, checking
the keys.

The FMUs reach the workers in one of two ways:

- ``files="bytes"`` (the default): the system's files (the SSD or SSP, the FMUs, the
  scenario) are sent once to every worker (``Client.scatter(..., broadcast=True)``), which
  writes them under its temporary folder. Nothing needs to be shared: a Kubernetes cluster,
  say.
- ``files="shared"``: the workers open the files at the paths the client has. Every worker
  must see them there: a Slurm cluster with a shared file system, say.
"""

from __future__ import annotations

import hashlib
import os
import tempfile
import threading
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

from . import SweepGrid, SweepRunner, grid as _grid

__all__ = ["sweep", "plan"]

# Worker-local state: the loaded runners, by the digest of their system and grid.
_RUNNERS: Dict[str, SweepRunner] = {}
_RUNNERS_LOCK = threading.Lock()


def _digest_files(paths: Sequence[Path]) -> str:
    digest = hashlib.sha256()
    for path in paths:
        digest.update(path.name.encode())
        digest.update(b"\0")
        digest.update(path.read_bytes())
        digest.update(b"\0")
    return digest.hexdigest()


def plan(grid: SweepGrid) -> Tuple[str, List[str]]:
    """The system's digest and each scenario's key: the SHA-256 of the digest and of what the
    scenario is (``SweepGrid.key``)."""
    system_digest = _digest_files(grid.files())
    keys = [
        hashlib.sha256(f"{system_digest}\n{grid.key(index)}".encode()).hexdigest()
        for index in range(len(grid))
    ]
    return system_digest, keys


def _bundle(files: Sequence[Path]) -> Tuple[Dict[str, bytes], Dict[Path, str]]:
    """The files by their path relative to their common folder (so that the relative paths an
    SSD names its FMUs by still hold), and each file's relative path."""
    root = Path(os.path.commonpath([str(p.parent) for p in files]))
    relative = {p: p.relative_to(root).as_posix() for p in files}
    return {relative[p]: p.read_bytes() for p in files}, relative


def _materialise(digest: str, bundle: Mapping[str, bytes]) -> Path:
    """Writes the bundle under the worker's temporary folder, once per digest."""
    folder = Path(tempfile.gettempdir()) / f"shipcosim-{digest[:16]}"
    done = folder / ".complete"
    if not done.exists():
        for name, data in bundle.items():
            target = folder / name
            target.parent.mkdir(parents=True, exist_ok=True)
            partial = target.with_suffix(target.suffix + f".{os.getpid()}.part")
            partial.write_bytes(data)
            os.replace(partial, target)
        done.touch()
    return folder


def _runner(spec: Mapping[str, Any], bundle: Optional[Mapping[str, bytes]]) -> SweepRunner:
    key = spec["runner_key"]
    with _RUNNERS_LOCK:
        runner = _RUNNERS.get(key)
        if runner is None:
            grid = SweepGrid.from_text(spec["grid_text"], Path(spec["grid_path"]))
            if bundle is not None:
                folder = _materialise(spec["system_digest"], bundle)
                scenario = spec["scenario_rel"]
                grid = grid.relocated(
                    folder / spec["system_rel"], folder / scenario if scenario else None
                )
            runner = SweepRunner(grid)
            _RUNNERS[key] = runner
        return runner


def _run_chunk(
    spec: Mapping[str, Any], bundle: Optional[Mapping[str, bytes]], indices: List[int]
) -> Dict[str, Any]:
    """On a worker: the rows of these scenarios, with their keys."""
    runner = _runner(spec, bundle)
    table = runner.run(indices)
    table["keys"] = [spec["keys"][i] for i in indices]
    return table


def sweep(
    spec: Union[str, "os.PathLike[str]", Mapping[str, Any]],
    client: Any,
    chunk_size: int = 50,
    *,
    base: Optional[Union[str, "os.PathLike[str]"]] = None,
    files: str = "bytes",
    retries: int = 3,
    parquet: Optional[Union[str, "os.PathLike[str]"]] = None,
):
    """Runs a sweep (a file or a dict, as :func:`shipcosim.sweep`) on the Dask ``client``, in
    chunks of ``chunk_size`` scenarios, and returns the rows in scenario order as a
    ``pandas.DataFrame`` equal, bit for bit, to :func:`shipcosim.sweep`'s (``run_seconds``
    aside). A chunk whose worker dies is run again (up to ``retries`` times, Dask's
    ``retries``); every scenario comes back exactly once. With ``parquet``, the table is also
    written there as a Parquet file (through pyarrow)."""
    import pandas

    if not isinstance(chunk_size, int) or isinstance(chunk_size, bool) or chunk_size < 1:
        raise ValueError(f"chunk_size must be a positive int, not {chunk_size!r}")
    if files not in ("bytes", "shared"):
        raise ValueError(f'files must be "bytes" or "shared", not {files!r}')
    grid = _grid(spec, base)
    count = len(grid)
    system_digest, keys = plan(grid)
    if isinstance(spec, Mapping):
        import json

        grid_text = json.dumps(dict(spec))
        grid_path = str((Path(base) if base is not None else Path.cwd()).resolve() / "<sweep dict>.json")
    else:
        grid_text = Path(spec).read_text()
        grid_path = str(Path(spec).resolve())
    run_files = [Path(p) for p in grid.files()]
    bundle_future = None
    system_rel = scenario_rel = None
    if files == "bytes":
        bundle, relative = _bundle(run_files)
        system_rel = relative[Path(grid.system)]
        if grid.scenario is not None:
            scenario_rel = relative[Path(grid.scenario)]
        # A file the workers read is not sent with the grid, but a relocated grid ignores it.
        # In a list: a dict given to scatter would be taken as Dask keys and their data.
        [bundle_future] = client.scatter([bundle], broadcast=True, hash=False)
    runner_key = hashlib.sha256(f"{system_digest}\n{files}\n{grid_path}\n{grid_text}".encode()).hexdigest()
    task_spec = {
        "runner_key": runner_key,
        "system_digest": system_digest,
        "grid_text": grid_text,
        "grid_path": grid_path,
        "system_rel": system_rel,
        "scenario_rel": scenario_rel,
        "keys": keys,
    }
    [spec_future] = client.scatter([task_spec], broadcast=True, hash=False)
    chunks = [list(range(start, min(start + chunk_size, count))) for start in range(0, count, chunk_size)]
    futures = client.map(
        _run_chunk,
        [spec_future] * len(chunks),
        [bundle_future] * len(chunks),
        chunks,
        pure=False,
        retries=retries,
    )
    tables = client.gather(futures)
    rows: Dict[int, Dict[str, Any]] = {}
    columns: Optional[List[str]] = None
    for table in tables:
        columns = table["columns"]
        data = table["data"]
        for position, index in enumerate(data["scenario"]):
            if table["keys"][position] != keys[index]:
                raise RuntimeError(f"scenario {index} came back with another key")
            row = {name: data[name][position] for name in columns}
            if index in rows and rows[index] != row and not _same_but_time(rows[index], row):
                raise RuntimeError(f"scenario {index} came back twice with other results")
            rows.setdefault(index, row)
    missing = [i for i in range(count) if i not in rows]
    if missing:
        raise RuntimeError(f"{len(missing)} scenarios did not come back, the first {missing[0]}")
    assert columns is not None or count == 0
    frame = pandas.DataFrame([rows[i] for i in range(count)], columns=columns)
    if parquet is not None:
        frame.to_parquet(parquet, index=False)
    return frame


def _same_but_time(a: Mapping[str, Any], b: Mapping[str, Any]) -> bool:
    import math

    for name, value in a.items():
        if name == "run_seconds":
            continue
        other = b[name]
        if isinstance(value, float) and math.isnan(value) and isinstance(other, float) and math.isnan(other):
            continue
        if value != other:
            return False
    return True
