"""Output: HDF5 snapshots, an XDMF index ParaView opens, diagnostics as netCDF for xarray.

Every file is written to a temporary name in its folder and renamed into place, so a run
that is killed leaves each finished file complete and readable. HDF5 and netCDF files are built
in memory and written as bytes: a full disk then fails a plain write (an OSError, the temporary
file removed) instead of leaving the HDF5 library in a broken state that crashes the process at
its next call (seen as segmentation faults at 2 of 6 tmpfs sizes).
"""
from __future__ import annotations

import os
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import h5py
import numpy as np
import xarray as xr

from .particles import KIND_NAMES

SNAPSHOT_FIELDS = ("x", "v", "rho", "p", "m", "h", "e", "id", "kind", "material")


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


@contextmanager
def atomic_path(path: Path) -> Iterator[Path]:
    """A temporary path beside ``path`` that is renamed to it when the block succeeds."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix="." + path.name, suffix=".tmp")
    os.close(fd)
    try:
        yield Path(tmp)
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; results are for others to read too
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def remove_stale_temporaries(folder: Path) -> list[Path]:
    """Delete the temporary files of writes a killed process left in ``folder`` and its
    subfolders (``atomic_path``'s names); returns them."""
    stale = [p for p in folder.rglob(".*.tmp") if p.is_file()]
    for path in stale:
        path.unlink()
    return stale


def write_text(path: Path, text: str) -> None:
    write_bytes(path, text.encode("utf-8"))


def write_bytes(path: Path, data: bytes | memoryview) -> None:
    """Write ``data`` to ``path`` atomically, synced to the disk before the rename."""
    with atomic_path(path) as tmp, open(tmp, "wb") as fh:
        fh.write(data)
        fh.flush()
        os.fsync(fh.fileno())


@contextmanager
def hdf5_image(path: Path) -> Iterator[h5py.File]:
    """An HDF5 file built in memory and written to ``path`` atomically when the block succeeds."""
    fh = h5py.File(path.name, "w", driver="core", backing_store=False)
    try:
        yield fh
        fh.flush()
        image = fh.id.get_file_image()
    finally:
        fh.close()
    write_bytes(path, image)


def write_snapshot(path: Path, fields: dict[str, np.ndarray], time: float, step: int) -> None:
    """One snapshot: a dataset per field present (x, v, rho, p, m, h, e, id, kind), in id order."""
    by_id = np.argsort(fields["id"], kind="stable")
    with hdf5_image(path) as fh:
        for name in SNAPSHOT_FIELDS:
            if name in fields:
                fh.create_dataset(name, data=fields[name][by_id])
        fh.attrs["time"] = time
        fh.attrs["step"] = step
        fh.attrs["dimension"] = fields["x"].shape[1]
        fh.attrs["kind_names"] = ",".join(f"{k}:{v}" for k, v in KIND_NAMES.items())


def _xdmf_data(arr: np.ndarray, file: str, name: str) -> str:
    """A DataItem reading dataset ``name`` of the snapshot ``file`` (relative to the index), typed
    as the array is (XDMF 3 names the number type ``DataType``, XDMF 2 ``NumberType``; the
    readers of both take either)."""
    number = {"i": "Int", "u": "UInt"}.get(arr.dtype.kind, "Float")
    shape = " ".join(str(k) for k in arr.shape)
    return (f'<DataItem Dimensions="{shape}" DataType="{number}" Precision="{arr.dtype.itemsize}" '
            f'Format="HDF">{file}:/{name}</DataItem>')


def _xdmf_attribute(name: str, arr: np.ndarray, file: str) -> str:
    kind = "Scalar" if arr.ndim == 1 else "Vector"
    return (f'        <Attribute Name="{name}" AttributeType="{kind}" Center="Node">\n'
            f"          {_xdmf_data(arr, file, name)}\n"
            f"        </Attribute>\n")


def _ids_are_rows(ids: np.ndarray) -> bool:
    """Whether the ids are 0..N-1, each once: then, a snapshot being in id order, its ``id``
    dataset is the row numbers (as particles.py numbers particles)."""
    n = len(ids)
    return n == 0 or (ids.min() == 0 and ids.max() == n - 1 and bool(np.bincount(ids, minlength=n).max() == 1))


def write_xdmf(path: Path, snapshots: list[tuple[float, str]], fields: dict[str, np.ndarray]) -> bool:
    """XDMF 3 temporal collection of the snapshots (poly-vertex grids) for ParaView and meshio.

    Each time is a grid whose data items point into its snapshot file. Its topology lists the
    vertices (vertex k is row k: meshio requires the list, and XDMF 3 readers count the cells
    from it): the snapshot's ``id`` dataset while the ids are the row numbers, else the numbers
    written out. ``x`` is the geometry and, like every other field, an attribute, as meshio's
    ``TimeSeriesReader`` reads the geometry of the first time only. XDMF has no one-dimensional
    geometry, so a 1D run writes none and this returns False.
    """
    n, dim = fields["x"].shape
    if dim == 1:
        return False
    geometry = {2: "XY", 3: "XYZ"}[dim]
    ids = fields["id"]
    listed = None if _ids_are_rows(ids) else " ".join(map(str, range(n)))
    grids = []
    for time, file in snapshots:
        vertices = (_xdmf_data(ids, file, "id") if listed is None else
                    f'<DataItem Dimensions="{n}" DataType="Int" Precision="8" Format="XML">{listed}</DataItem>')
        attributes = "".join(_xdmf_attribute(name, fields[name], file) for name in SNAPSHOT_FIELDS if name in fields)
        grids.append(
            f'      <Grid Name="particles" GridType="Uniform">\n'
            f'        <Time Value="{float(time)!r}"/>\n'
            f'        <Topology TopologyType="Polyvertex" NumberOfElements="{n}" NodesPerElement="1">\n'
            f"          {vertices}\n"
            f"        </Topology>\n"
            f'        <Geometry GeometryType="{geometry}">\n'
            f"          {_xdmf_data(fields['x'], file, 'x')}\n"
            f"        </Geometry>\n{attributes}      </Grid>\n"
        )
    text = (
        '<?xml version="1.0" ?>\n<Xdmf Version="3.0">\n  <Domain>\n'
        '    <Grid Name="run" GridType="Collection" CollectionType="Temporal">\n'
        + "".join(grids)
        + "    </Grid>\n  </Domain>\n</Xdmf>\n"
    )
    write_text(path, text)
    return True


def write_diagnostics(path: Path, rows: list[dict[str, Any]], attrs: dict[str, Any],
                      extra: xr.Dataset | None = None) -> None:
    """Diagnostics over output times as a netCDF file ``xarray.open_dataset`` reads, with the
    variables of ``extra`` (the probes' samples, over their own times)."""
    if not rows:
        return
    data_vars: dict[str, Any] = {}
    for key in rows[0]:
        if key == "time":
            continue
        values = np.array([row[key] for row in rows])
        dims = ("time",) if values.ndim == 1 else ("time", "component")
        data_vars[key] = (dims, values)
    ds = xr.Dataset(data_vars, coords={"time": [row["time"] for row in rows]}, attrs=attrs)
    if extra is not None:
        ds = ds.merge(extra)
    write_bytes(path, netcdf_bytes(ds))


def netcdf_bytes(ds: xr.Dataset) -> bytes | memoryview:
    """``ds`` as the bytes of a netCDF-4 file. Inside a dask distributed worker xarray would guard
    the in-memory target with a distributed lock, which cannot name one; the write is local, so it
    runs on dask's synchronous scheduler."""
    try:
        import dask
    except ImportError:
        return ds.to_netcdf(engine="h5netcdf")
    with dask.config.set(scheduler="synchronous"):
        return ds.to_netcdf(engine="h5netcdf")


def read_snapshot(path: str | Path) -> xr.Dataset:
    """A snapshot as an xarray Dataset over particles (vectors get a ``component`` axis)."""
    with h5py.File(path, "r") as fh:
        data_vars = {}
        for name in fh:
            arr = fh[name][()]
            dims = ("particle",) if arr.ndim == 1 else ("particle", "component")
            data_vars[name] = (dims, arr)
        attrs = {k: (v.item() if hasattr(v, "item") else v) for k, v in fh.attrs.items()}
    return xr.Dataset(data_vars, attrs=attrs)
