"""Python API: the same actions as the command line."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import h5py
import numpy as np
import xarray as xr
from xarray.backends import BackendArray
from xarray.core import indexing

from .config import ResolvedConfig, load_config
from .export import snapshot_times
from .io import read_snapshot
from .runner import RunResult
from .runner import run as _run_config


def run(config: ResolvedConfig | str | Path, outdir: str | Path | None = None, overrides: list[str] | None = None,
        progress: bool | None = None, resume: bool = False) -> RunResult:
    """Run a config (a path or a loaded config) and return what it did; like ``sphfw run``
    (``resume``: like ``sphfw run --resume outdir``)."""
    cfg = config if isinstance(config, ResolvedConfig) else load_config(config, overrides)
    return _run_config(cfg, Path(outdir) if outdir is not None else None, progress, resume=resume)


class _SnapshotField(BackendArray):
    """One snapshot dataset over every snapshot file, as a (time, particle[, component]) array
    read only where it is indexed (xarray's backend-array protocol, as its own file backends do)."""

    def __init__(self, files: list[Path], name: str, shape: tuple[int, ...], dtype: np.dtype) -> None:
        self.files, self.name = files, name
        self.shape = (len(files), *shape)
        self.dtype = dtype

    def __getitem__(self, key: indexing.ExplicitIndexer) -> np.ndarray:
        return indexing.explicit_indexing_adapter(key, self.shape, indexing.IndexingSupport.OUTER, self._read)

    def _read(self, key: tuple[Any, ...]) -> np.ndarray:
        times, rest = np.arange(len(self.files))[key[0]], key[1:]
        out = []
        for t in np.atleast_1d(times):
            with h5py.File(self.files[t], "r") as fh:
                out.append(np.asarray(fh[self.name][()][rest]))
        return np.stack(out) if np.ndim(times) else out[0]


@dataclass
class RunData:
    """A run folder: its diagnostics and snapshots, read lazily."""

    path: Path

    @property
    def diagnostics(self) -> xr.Dataset:
        with xr.open_dataset(self.path / "diagnostics.nc", engine="h5netcdf") as ds:
            return ds.load()

    @property
    def snapshot_files(self) -> list[Path]:
        return sorted((self.path / "snapshots").glob("snap_*.h5"))

    @property
    def times(self) -> np.ndarray:
        """Snapshot times, read from the files' attributes only."""
        return snapshot_times(self.snapshot_files)

    def snapshot(self, index: int) -> xr.Dataset:
        return read_snapshot(self.snapshot_files[index])

    @property
    def snapshots(self) -> xr.Dataset:
        """Every snapshot as one dataset over (time, particle[, component]), particles in id
        order, read from the files only when values are used:
        ``run.snapshots["p"].sel(time=0.5, method="nearest")`` reads one file's p."""
        files = self.snapshot_files
        if not files:
            raise FileNotFoundError(f"{self.path} holds no snapshot")
        with h5py.File(files[0], "r") as fh:
            layout = {name: (fh[name].shape, fh[name].dtype) for name in fh}
        data_vars = {}
        for name, (shape, dtype) in layout.items():
            dims = ("time", "particle") if len(shape) == 1 else ("time", "particle", "component")
            data_vars[name] = xr.Variable(dims, indexing.LazilyIndexedArray(_SnapshotField(files, name, shape, dtype)))
        return xr.Dataset(data_vars, coords={"time": self.times})


def open_run(path: str | Path) -> RunData:
    """Open a run folder written by ``sphfw run``."""
    path = Path(path)
    if not (path / "diagnostics.nc").exists():
        raise FileNotFoundError(f"{path} is not a sphfw run folder (no diagnostics.nc)")
    return RunData(path)
