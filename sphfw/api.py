"""Python API: the same actions as the command line."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import h5py
import numpy as np
import xarray as xr

from .config import ResolvedConfig, load_config
from .io import read_snapshot
from .runner import RunResult
from .runner import run as _run_config


def run(config: ResolvedConfig | str | Path, outdir: str | Path | None = None, overrides: list[str] | None = None,
        progress: bool | None = None) -> RunResult:
    """Run a config (a path or a loaded config) and return what it did; like ``sphfw run``."""
    cfg = config if isinstance(config, ResolvedConfig) else load_config(config, overrides)
    return _run_config(cfg, Path(outdir) if outdir is not None else None, progress)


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
        times = []
        for path in self.snapshot_files:
            with h5py.File(path, "r") as fh:
                times.append(float(fh.attrs["time"]))
        return np.array(times)

    def snapshot(self, index: int) -> xr.Dataset:
        return read_snapshot(self.snapshot_files[index])


def open_run(path: str | Path) -> RunData:
    """Open a run folder written by ``sphfw run``."""
    path = Path(path)
    if not (path / "diagnostics.nc").exists():
        raise FileNotFoundError(f"{path} is not a sphfw run folder (no diagnostics.nc)")
    return RunData(path)
