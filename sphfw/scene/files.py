"""Readers of the geometry files a scene names: closed triangle meshes (trimesh) and point sets
(.npy or CSV), checked and size-limited, cached by path, modification time and size."""
from __future__ import annotations

import functools
import warnings
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    import trimesh


MAX_GEOMETRY_BYTES = 256 << 20
"""A mesh or point file larger than this (256 MiB: 10 million 3D points in .npy, the default
``scene.max_particles``) is refused unread."""
SURFACE_SUFFIXES = (".stl", ".obj", ".ply", ".off")
"""Mesh formats ``load_surface`` reads (trimesh's own parsers, no external resources)."""
POINT_SUFFIXES = (".csv", ".npy")


class GeometryFileError(ValueError):
    """A mesh or point file that cannot be used: missing, too large, unreadable, not a closed
    surface, of the wrong shape, or its optional dependency not installed."""


def _regular_file(path: str, suffixes: tuple[str, ...]) -> tuple[str, int, int]:
    """(path, modification time, size) of a regular file of one of the ``suffixes``: a device
    or a pipe (/dev/zero) would never end, and the time and size key the caches below."""
    file = Path(path)
    if file.suffix.lower() not in suffixes:
        raise GeometryFileError(f"{path}: not a {', '.join(suffixes)} file")
    try:
        stat = file.stat() if file.is_file() else None
    except (OSError, ValueError) as exc:  # a name too long, a NUL byte in it
        raise GeometryFileError(f"{path}: cannot read it ({exc})") from None
    if stat is None:
        raise GeometryFileError(f"{path}: {'not a regular file' if file.exists() else 'no such file'}")
    if stat.st_size > MAX_GEOMETRY_BYTES:
        raise GeometryFileError(f"{path}: larger than {MAX_GEOMETRY_BYTES >> 20} MiB; refused unread")
    return str(file), stat.st_mtime_ns, stat.st_size


def load_surface(path: str) -> trimesh.Trimesh:
    """The closed, consistently wound triangle mesh in a file (metres), its normals outward; read
    once per process (the same object each call: do not change it), with trimesh, and rtree for
    its nearest-point queries (``pip install 'sphfw[stl]'``)."""
    return _read_surface(*_regular_file(path, SURFACE_SUFFIXES))


@functools.lru_cache(maxsize=8)
def _read_surface(path: str, mtime: int, size: int) -> trimesh.Trimesh:
    try:
        import rtree  # noqa: F401  (trimesh's nearest-point queries need it)
        import trimesh
    except ImportError as exc:
        raise GeometryFileError(f"{path}: reading a mesh needs trimesh and rtree ({exc}); "
                                "pip install 'sphfw[stl]'") from None
    try:
        mesh = trimesh.load(path, force="mesh")
    except Exception as exc:  # noqa: BLE001  (trimesh's parsers raise many kinds)
        raise GeometryFileError(f"{path}: cannot read a mesh from it ({type(exc).__name__}: {exc})") from None
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise GeometryFileError(f"{path}: holds no triangles")
    if not mesh.is_watertight:
        edges = len(trimesh.grouping.group_rows(mesh.edges_sorted, require_count=1))
        raise GeometryFileError(f"{path}: not a closed surface ({edges} edges bound a single triangle); "
                                "a solid or a fluid region needs a watertight mesh")
    if not mesh.is_winding_consistent:
        raise GeometryFileError(f"{path}: its triangles' windings disagree (some face inwards, some outwards)")
    if mesh.volume < 0.0:
        mesh.invert()  # normals inwards: the mirror's normal on the surface must point out
    return mesh


def load_points(path: str) -> np.ndarray:
    """Particle positions (N, D) from a .npy array or a CSV file with a header naming its
    coordinate columns x[, y[, z]] (other columns are ignored); read once per process."""
    return _read_points(*_regular_file(path, POINT_SUFFIXES))


@functools.lru_cache(maxsize=8)
def _read_points(path: str, mtime: int, size: int) -> np.ndarray:
    try:
        if path.lower().endswith(".npy"):
            points = np.load(path, allow_pickle=False)
        else:
            points = _read_csv(path)
    except GeometryFileError:
        raise
    except (OSError, ValueError, EOFError) as exc:  # EOFError: a truncated .npy
        raise GeometryFileError(f"{path}: cannot read points from it ({exc})") from None
    if points.ndim != 2 or not 1 <= points.shape[1] <= 3 or points.dtype.kind not in "fiu":
        raise GeometryFileError(f"{path}: needs an array of numbers of shape (N, D), D = 1, 2 or 3; "
                                f"has {points.dtype} {points.shape}")
    if len(points) == 0:
        raise GeometryFileError(f"{path}: holds no points")
    points = np.ascontiguousarray(points, dtype=float)
    if not np.isfinite(points).all():
        raise GeometryFileError(f"{path}: holds non-finite coordinates")
    points.setflags(write=False)  # one cached array serves every caller
    return points


def _read_csv(path: str) -> np.ndarray:
    """The x[, y[, z]] columns of a CSV file, named in its header (quotes and case ignored)."""
    with open(path, encoding="utf-8") as fh:
        names = [name.strip().strip('"').strip("'").strip().lower() for name in fh.readline().split(",")]
    axes = [axis for axis in "xyz" if axis in names]
    if axes != list("xyz"[:len(axes)]) or not axes:
        raise GeometryFileError(f"{path}: its header line must name the coordinate columns x, y (2D) and z "
                                f"(3D); it names {names}")
    with warnings.catch_warnings():  # a file of a header only: no points, said by the caller
        warnings.simplefilter("ignore", UserWarning)
        return np.loadtxt(path, delimiter=",", skiprows=1, usecols=[names.index(a) for a in axes], ndmin=2)
