"""Export of a run's snapshots to VTK: one XML PolyData file (``.vtp``) per snapshot, a vertex per
particle and every snapshot dataset as point data, plus a ``.pvd`` collection that gives ParaView
the times. ``sphfw export RUN --vtk`` calls :func:`export_vtk`.

The files are written directly (XML with base64-encoded little-endian binary arrays, the format
VTK itself writes with ``SetDataModeToBinary``), so the export needs no library beyond numpy and
h5py: meshio writes no ``.vtp`` and VTK is too heavy to be a runtime dependency. The reading of a
run folder (:func:`snapshot_files`, :func:`read_fields`, :class:`RunInputError`) is shared with
``sphfw.plotting``.
"""
from __future__ import annotations

import base64
from pathlib import Path
from typing import Any
from xml.sax.saxutils import quoteattr

import h5py
import numpy as np

from .errors import ConfigError
from .io import atomic_path, write_text


class RunInputError(ConfigError):
    """Bad input to ``sphfw plot``, ``animate`` or ``export`` (exit 2): not a run folder, an unknown
    field, a time outside the run, an output name whose extension is not one the command writes."""


def snapshot_files(run_path: str | Path) -> list[Path]:
    """The snapshot files of a run folder written by ``sphfw run``, in output order.

    Raises :class:`RunInputError` when ``run_path`` is no folder or holds no snapshots."""
    run = Path(run_path)
    if not run.is_dir():
        raise RunInputError(f"{run}: no such run folder")
    files = sorted((run / "snapshots").glob("snap_*.h5"))
    if not files:
        why = "no diagnostics.nc and no snapshots" if not (run / "diagnostics.nc").exists() else "no snapshots"
        raise RunInputError(f"{run}: not a sphfw run folder ({why}/snap_*.h5); `sphfw run CONFIG -o {run}` writes one")
    return files


def read_fields(path: Path) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
    """Every dataset of a snapshot file and its attributes (time, step, dimension, ...)."""
    try:
        with h5py.File(path, "r") as fh:
            fields = {name: fh[name][()] for name in fh}
            attrs = {k: (v.item() if hasattr(v, "item") else v) for k, v in fh.attrs.items()}
    except OSError as exc:
        raise RunInputError(f"{path}: not a readable snapshot ({exc})") from None
    if "x" not in fields or "time" not in attrs:
        raise RunInputError(f"{path}: not a sphfw snapshot (no dataset x or no attribute time)")
    _check_shapes(path, fields, attrs)
    return fields, attrs


def _check_shapes(path: Path, fields: dict[str, np.ndarray], attrs: dict[str, Any]) -> None:
    """One row per particle in every dataset, positions and vectors with the run's dimension."""
    x = fields["x"]
    dimension = attrs.get("dimension", x.shape[-1] if x.ndim == 2 else None)
    if x.ndim != 2 or x.shape[1] != dimension or dimension not in (1, 2, 3):
        raise RunInputError(f"{path}: x has shape {x.shape}, not (particles, {dimension}): a damaged snapshot")
    for name, values in fields.items():
        if values.shape[:1] != x.shape[:1] or values.ndim > 2 or (values.ndim == 2 and values.shape[1] != dimension):
            raise RunInputError(f"{path}: {name} has shape {values.shape}, but x has {x.shape}: a damaged snapshot "
                                "(each dataset has one row per particle, vectors one column per dimension)")


def snapshot_times(files: list[Path]) -> np.ndarray:
    """The ``time`` attribute of each snapshot file, reading nothing else."""
    times = []
    for path in files:
        try:
            with h5py.File(path, "r") as fh:
                times.append(float(fh.attrs["time"]))
        except (OSError, KeyError) as exc:
            raise RunInputError(f"{path}: not a sphfw snapshot ({exc})") from None
    return np.array(times)


_VTK_TYPES = {np.dtype("<f8"): "Float64", np.dtype("<f4"): "Float32", np.dtype("<i8"): "Int64",
              np.dtype("<i4"): "Int32", np.dtype("<u1"): "UInt8"}


def _three(arr: np.ndarray) -> np.ndarray:
    """(N, D) -> (N, 3) with zeros in the missing components: VTK's points and vectors are 3D."""
    out = np.zeros((arr.shape[0], 3), dtype=arr.dtype)
    out[:, : arr.shape[1]] = arr
    return out


def _data_array(name: str, arr: np.ndarray, indent: str, tuples: bool = False) -> str:
    """One ``DataArray`` element, inline binary: base64 of a UInt64 byte count and the data."""
    if arr.dtype.kind == "b":
        arr = arr.astype(np.uint8)
    arr = np.ascontiguousarray(arr, dtype=arr.dtype.newbyteorder("<"))
    if arr.dtype not in _VTK_TYPES:
        arr = arr.astype("<f8" if arr.dtype.kind == "f" else "<i8")
    components = 1 if arr.ndim == 1 else arr.shape[1]
    raw = arr.tobytes()
    payload = base64.b64encode(np.uint64(len(raw)).tobytes() + raw).decode("ascii")
    extra = f' NumberOfComponents="{components}"' if components != 1 else ""
    if tuples:  # field data: VTK wants the tuple count stated
        extra += f' NumberOfTuples="{arr.shape[0]}"'
    return (f'{indent}<DataArray type="{_VTK_TYPES[arr.dtype]}" Name={quoteattr(name)}{extra} format="binary">'
            f"{payload}</DataArray>\n")


def vtp_text(fields: dict[str, np.ndarray], time: float, step: int) -> str:
    """The XML PolyData file of one snapshot: positions as points, a vertex cell per particle,
    every other dataset as point data (vectors padded to 3 components), time and step as field
    data (``TimeValue`` is the name ParaView reads a file's time from)."""
    x = fields["x"]
    x = x.reshape(-1, 1) if x.ndim == 1 else x
    n = x.shape[0]
    point_data = ""
    vectors = []
    for name, arr in fields.items():
        if name == "x" or arr.shape[:1] != (n,) or arr.ndim > 2:
            continue
        if arr.ndim == 2:
            vectors.append(name)
            arr = _three(arr)
        point_data += _data_array(name, arr, "        ")
    scalars = next((s for s in ("p", "rho") if s in fields), None)
    tags = (f' Scalars="{scalars}"' if scalars else "") + (f' Vectors="{vectors[0]}"' if vectors else "")
    field_data = (_data_array("TimeValue", np.array([time], dtype="<f8"), "      ", tuples=True)
                  + _data_array("step", np.array([step], dtype="<i8"), "      ", tuples=True))
    return (
        '<?xml version="1.0"?>\n'
        '<VTKFile type="PolyData" version="1.0" byte_order="LittleEndian" header_type="UInt64">\n'
        "  <PolyData>\n"
        f"    <FieldData>\n{field_data}    </FieldData>\n"
        f'    <Piece NumberOfPoints="{n}" NumberOfVerts="{n}" NumberOfLines="0" NumberOfStrips="0" NumberOfPolys="0">\n'
        f"      <PointData{tags}>\n{point_data}      </PointData>\n"
        f"      <Points>\n{_data_array('Points', _three(x.astype('<f8')), '        ')}      </Points>\n"
        "      <Verts>\n"
        + _data_array("connectivity", np.arange(n, dtype="<i8"), "        ")
        + _data_array("offsets", np.arange(1, n + 1, dtype="<i8"), "        ")
        + "      </Verts>\n    </Piece>\n  </PolyData>\n</VTKFile>\n"
    )


def pvd_text(entries: list[tuple[float, str]]) -> str:
    """A ParaView collection of the files ``entries`` (time, file name relative to the .pvd)."""
    lines = "".join(f'    <DataSet timestep="{time!r}" group="" part="0" file={quoteattr(name)}/>\n'
                    for time, name in entries)
    return ('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">\n'
            f"  <Collection>\n{lines}  </Collection>\n</VTKFile>\n")


def export_vtk(run_path: str | Path, outdir: str | Path | None = None) -> Path:
    """Write ``snap_NNNNN.vtp`` per snapshot of the run and ``particles.pvd`` listing them with
    their times into ``outdir`` (default ``RUN/vtk``); return the path of the ``.pvd`` file.
    Each file is written to a temporary name and renamed, so an interrupted export leaves only
    complete files (the ``.pvd`` last)."""
    files = snapshot_files(run_path)
    out = Path(outdir) if outdir is not None else Path(run_path) / "vtk"
    if out.exists() and not out.is_dir():
        raise RunInputError(f"{out}: exists and is not a folder")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise RunInputError(f"{out}: cannot create the export folder ({exc.strerror})") from None
    entries = []
    for path in files:
        fields, attrs = read_fields(path)
        name = path.with_suffix(".vtp").name
        with atomic_path(out / name) as tmp:
            tmp.write_text(vtp_text(fields, float(attrs["time"]), int(attrs.get("step", 0))), encoding="ascii")
        entries.append((float(attrs["time"]), name))
    pvd = out / "particles.pvd"
    write_text(pvd, pvd_text(entries))
    return pvd

