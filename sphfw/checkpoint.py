"""Checkpoints: everything a run needs to continue bit for bit as if it had never stopped.

A checkpoint is taken only between two steps at which the particles are about to be re-sorted by
cell (every ``SORT_EVERY`` steps): there the next step drops the Verlet list and rebuilds it from
the re-sorted positions, so a resumed run walks the same pairs in the same order as an unstopped
one and its arithmetic, dt sequence included, is identical. Any other moment would resume with a
freshly built list in a different pair order and differ at round-off from the first step on.

The file holds every particle field, the rates of the current state (the next step's first
stage reads them), the integrator's memory, the time-step controller's last dt and the run
loop's bookkeeping (snapshots written, diagnostics rows, next output time); it is written to a
temporary name and renamed, so a kill while writing leaves the previous checkpoint intact.
"""
from __future__ import annotations

import hashlib
import json
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import h5py
import numpy as np
import yaml

from .errors import ConfigError
from .io import hdf5_image
from .simulation import SORT_EVERY, Simulation

CHECKPOINT_FILE = "checkpoint.h5"
ARRAY_GROUPS = ("fields", "rates", "memory")
RESUMABLE_CHANGES = {("run", "t_end"), ("run", "max_steps"), ("run", "progress"), ("run", "checkpoint_minutes"),
                     ("run", "parallel"), ("output", "dir")}
"""Config keys a resumed run may change: where it stops, how it reports and how its loops are
compiled (a serial build gives the threaded one's bits), never what it computes."""


@dataclass
class RunBookkeeping:
    """What the run loop has written so far: snapshot (time, file) pairs, diagnostics rows and the
    next output time; with the wall time spent stepping before the checkpoint."""

    snapshots: list[tuple[float, str]]
    rows: list[dict[str, Any]]
    next_output: float
    probe_rows: list[dict[str, Any]] = field(default_factory=list)
    next_probe: float = 0.0
    wall_seconds: float = 0.0


def can_checkpoint(sim: Simulation) -> bool:
    """Whether the next step starts with a re-sort (the only moment a resume is exact)."""
    return sim.state.step % SORT_EVERY == 0


def _jsonable(value: Any) -> Any:
    """The numpy values of diagnostics rows as JSON ones (json.dumps calls this for what it cannot write)."""
    if isinstance(value, np.ndarray | np.generic):
        return value.tolist()
    raise TypeError(f"cannot store {type(value).__name__} in a checkpoint")


def _checksum(groups: dict[str, dict[str, np.ndarray]], attrs: dict[str, Any]) -> str:
    """SHA-256 of every array (group, name, dtype, shape, bytes) and every attribute, in a fixed order."""
    digest = hashlib.sha256()
    for group in ARRAY_GROUPS:
        for name in sorted(groups[group]):
            array = np.ascontiguousarray(groups[group][name])
            digest.update(f"{group}/{name}:{array.dtype.str}:{array.shape}".encode())
            digest.update(array.tobytes())
    for key in sorted(attrs):
        digest.update(f"{key}={attrs[key]!r}".encode())
    return digest.hexdigest()


def write_checkpoint(path: Path, sim: Simulation, books: RunBookkeeping, config_yaml: str) -> None:
    """Write the state of ``sim`` and the loop's bookkeeping to ``path`` (atomically), with a
    checksum of all of it that ``restore`` verifies."""
    assert can_checkpoint(sim), "a checkpoint is exact only before a re-sort step"
    state = sim.state
    groups = dict(zip(ARRAY_GROUPS, (state.fields, state.rates, state.memory)))
    attrs = {
        "time": float(state.time), "step": int(state.step), "dt": float(sim.dt), "dt_limit": str(sim.dt_limit),
        "dt_first": float(sim.dt_first), "neighbour_list_builds": int(sim.evaluate.rebuilds), "config": config_yaml,
        "health_warnings": json.dumps(sim.health.warnings if sim.health is not None else {}),
        "bookkeeping": json.dumps(asdict(books), default=_jsonable),
    }
    with hdf5_image(path) as fh:
        for group, arrays in groups.items():
            grp = fh.create_group(group)
            for name, array in arrays.items():
                grp.create_dataset(name, data=array)
        fh.attrs.update(attrs)
        fh.attrs["checksum"] = _checksum(groups, attrs)


def _config_changes(saved: str, current: str) -> list[str]:
    """Dotted keys whose values differ between two resolved configs, into lists of the same
    length (``scene.walls.0.inner.upper``); a key one side leaves out equals a null on the other
    (a resolved config of an earlier version listed every wall shape key, null but one)."""
    changes: list[str] = []

    def walk(a: Any, b: Any, path: tuple[str, ...]) -> None:
        if isinstance(a, dict) and isinstance(b, dict):
            for key in sorted(set(a) | set(b), key=str):
                walk(a.get(key), b.get(key), (*path, str(key)))
        elif isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
            for k, (x, y) in enumerate(zip(a, b)):
                walk(x, y, (*path, str(k)))
        elif a != b and path[:2] not in RESUMABLE_CHANGES:
            changes.append(".".join(path))

    walk(yaml.safe_load(saved), yaml.safe_load(current), ())
    return changes


def restore(path: Path, sim: Simulation, config_yaml: str) -> RunBookkeeping:
    """Put the checkpointed state into ``sim`` (built from the same config) and return the
    run loop's bookkeeping. A config that computes something else is refused."""
    if not path.exists():
        raise ConfigError(f"--resume: {path.parent} holds no checkpoint ({CHECKPOINT_FILE}); only a run that wrote "
                          "one (run.checkpoint_minutes, or on SIGINT/SIGTERM) can be resumed")
    try:
        fh = h5py.File(path, "r")
    except OSError as exc:
        raise ConfigError(f"--resume: cannot read {path}: {exc}") from None
    try:
        with fh:
            groups, attrs = _read_checked(fh, path)
    except (OSError, KeyError, ValueError, TypeError) as exc:  # HDF5 read errors of a damaged file
        raise ConfigError(f"--resume: {path} is damaged ({type(exc).__name__}: {exc}); refused") from None
    changes = _config_changes(attrs["config"], config_yaml)
    if changes:
        raise ConfigError(f"--resume: the config differs from the checkpointed run's at {', '.join(changes)}; "
                          f"a resumed run may change only {', '.join('.'.join(k) for k in sorted(RESUMABLE_CHANGES))}")
    state = sim.state
    _check_arrays(path, groups, state)
    for group, arrays in zip(ARRAY_GROUPS, (state.fields, state.rates, state.memory)):
        arrays.update(groups[group])
    state.time, state.step = float(attrs["time"]), int(attrs["step"])
    sim.dt, sim.dt_limit, sim.dt_first = float(attrs["dt"]), str(attrs["dt_limit"]), float(attrs["dt_first"])
    sim.evaluate.neighbours = None  # the next step re-sorts and rebuilds it, as the unstopped run does
    sim.evaluate.rebuilds = int(attrs["neighbour_list_builds"])
    if sim.health is not None:
        sim.health.warnings = json.loads(attrs["health_warnings"])
    books = json.loads(attrs["bookkeeping"])
    books["snapshots"] = [(float(t), str(name)) for t, name in books["snapshots"]]
    return RunBookkeeping(**books)


CHECKPOINT_ATTRS = ("time", "step", "dt", "dt_limit", "dt_first", "neighbour_list_builds", "config",
                    "health_warnings", "bookkeeping", "checksum")


def _read_checked(fh: h5py.File, path: Path) -> tuple[dict[str, dict[str, np.ndarray]], dict[str, Any]]:
    """Every array and attribute of an open checkpoint, refused unless its checksum matches."""
    missing = [key for key in CHECKPOINT_ATTRS if key not in fh.attrs] + [g for g in ARRAY_GROUPS if g not in fh]
    if missing:
        raise ConfigError(f"--resume: {path} lacks {', '.join(missing)}: not a complete sphfw checkpoint; refused")
    groups = {group: {name: np.ascontiguousarray(data[()]) for name, data in fh[group].items()}
              for group in ARRAY_GROUPS}
    attrs = {key: fh.attrs[key] for key in CHECKPOINT_ATTRS}
    attrs = {key: value.item() if isinstance(value, np.generic) else value for key, value in attrs.items()}
    expected = attrs.pop("checksum")
    if _checksum(groups, attrs) != expected:
        raise ConfigError(f"--resume: {path} does not match the checksum written with it (damaged or edited "
                          "after the run wrote it); refused")
    return groups, attrs


def _check_arrays(path: Path, groups: dict[str, dict[str, np.ndarray]], state: Any) -> None:
    """The checkpoint's fields and rates are those of the scheme being resumed (names, dtypes,
    shapes, one row per particle) and its evolved fields are finite."""
    rows = groups["fields"].get("x", np.zeros((0, 0))).shape[0]
    for group, current in (("fields", state.fields), ("rates", state.rates)):
        saved = groups[group]
        if set(saved) != set(current):
            raise ConfigError(f"--resume: {path} {group} {sorted(saved)} are not the scheme's {sorted(current)}; "
                              "refused")
        for name, array in saved.items():
            want = current[name]
            if array.dtype != want.dtype or array.shape[1:] != want.shape[1:] or array.shape[:1] != (rows,):
                raise ConfigError(f"--resume: {path} {group}/{name} is {array.dtype} {array.shape}, the scheme's is "
                                  f"{want.dtype} ({rows}, {', '.join(map(str, want.shape[1:]))}); refused")
    for name in groups["memory"]:
        if groups["memory"][name].shape[:1] != (rows,):
            raise ConfigError(f"--resume: {path} memory/{name} has {groups['memory'][name].shape[:1]} rows, not "
                              f"{rows}; refused")
    for name in (*state.evolved, "m", "h"):
        if name in groups["fields"] and not np.isfinite(groups["fields"][name]).all():
            raise ConfigError(f"--resume: {path} holds non-finite values of {name}; refused")
