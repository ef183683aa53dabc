"""The shapes a scene is made of, as a config writes them: boxes, planes, spheres, cylinders,
polygons and files (meshes, point sets); each checks itself against the scene's dimension."""
from __future__ import annotations

import os
from pathlib import Path
from typing import Any, ClassVar, Literal

import numpy as np
from pydantic import Field, model_validator

from ..errors import ConfigError
from ..models import StrictModel
from . import geometry, solids
from .files import GeometryFileError, load_points, load_surface

SURFACE_DESCRIPTION = ("a closed triangle mesh file (STL, OBJ, PLY or OFF; m), relative to the config's folder "
                       "(needs pip install 'sphfw[stl]')")
POLYGON_DESCRIPTION = "the vertices (m) of a closed polygon, the last joined to the first (2D)"
POINTS_DESCRIPTION = ("a file of particle positions (m), relative to the config's folder: .npy of shape (N, D), or "
                      "CSV with a header naming the columns x, y (2D) and z (3D)")


class Strict(StrictModel):
    pass


class Box(Strict):
    """An axis-aligned box [lower, upper] (m), one entry per dimension."""

    lower: list[float] = Field(json_schema_extra={"unit": "m"}, description="lower corner (m)")
    upper: list[float] = Field(json_schema_extra={"unit": "m"}, description="upper corner (m)")

    def check(self, where: str, dim: int) -> None:
        for corner in ("lower", "upper"):
            if len(getattr(self, corner)) != dim:
                raise ConfigError(f"{where}.{corner}: needs {dim} coordinates (scene.dimension = {dim})")
        if any(u <= lo for lo, u in zip(self.lower, self.upper)):
            raise ConfigError(f"{where}: upper must exceed lower in every coordinate")

    def corners(self) -> tuple[np.ndarray, np.ndarray]:
        return np.asarray(self.lower, dtype=float), np.asarray(self.upper, dtype=float)


class Plane(Strict):
    """A 3D rectangle corner + s u + t v (0 <= s, t <= 1), u and v perpendicular; the fluid is on
    the side u x v points to, the wall rows behind it."""

    corner: list[float] = Field(json_schema_extra={"unit": "m"}, description="a corner of the rectangle (m)")
    edges: list[list[float]] = Field(json_schema_extra={"unit": "m"},
                                     description="[u, v]: the two edges from the corner (m), perpendicular; "
                                                 "u x v points into the fluid (u along x, v along y: a floor)")

    def check(self, where: str, dim: int) -> None:
        if dim != 3:
            raise ConfigError(f"{where}: planes are 3D walls (scene.dimension = {dim}); use a polyline or inner boxes")
        if len(self.corner) != 3 or len(self.edges) != 2 or any(len(e) != 3 for e in self.edges):
            raise ConfigError(f"{where}: needs a corner of 3 coordinates and two edges of 3 components")
        u, v = np.asarray(self.edges, dtype=float)
        lengths = np.sqrt(u @ u), np.sqrt(v @ v)
        if min(lengths) <= 0.0:
            raise ConfigError(f"{where}.edges: an edge has zero length")
        if abs(u @ v) > 1e-9 * lengths[0] * lengths[1]:
            raise ConfigError(f"{where}.edges: u and v must be perpendicular (u . v = {u @ v:g})")


class Sphere(Strict):
    """A ball (3D) or a disc (2D)."""

    centre: list[float] = Field(json_schema_extra={"unit": "m"}, description="centre (m), one entry per dimension")
    radius: float = Field(gt=0, json_schema_extra={"unit": "m"}, description="radius (m)")

    def check(self, where: str, dim: int) -> None:
        if len(self.centre) != dim:
            raise ConfigError(f"{where}.centre: needs {dim} coordinates (scene.dimension = {dim})")

    def solid(self) -> solids.Sphere:
        return solids.Sphere(np.asarray(self.centre, dtype=float), self.radius)


class Cylinder(Strict):
    """A circular cylinder along a coordinate axis, with flat end caps (3D)."""

    centre: list[float] = Field(json_schema_extra={"unit": "m"}, description="the middle of its axis (m), 3 coordinates")
    radius: float = Field(gt=0, json_schema_extra={"unit": "m"}, description="radius (m)")
    length: float = Field(gt=0, json_schema_extra={"unit": "m"}, description="length along the axis, cap to cap (m)")
    axis: Literal["x", "y", "z"] = Field("z", json_schema_extra={"unit": "-"}, description="the axis it lies along")

    def check(self, where: str, dim: int) -> None:
        if dim != 3:
            raise ConfigError(f"{where}: cylinders are 3D (scene.dimension = {dim}); a disc is a sphere in 2D")
        if len(self.centre) != 3:
            raise ConfigError(f"{where}.centre: needs 3 coordinates")

    def caps(self) -> tuple[str, str]:
        """The names of its end caps (the sides along its axis)."""
        return geometry.side_names(3)["xyz".index(self.axis)]

    def solid(self, open_caps: tuple[str, ...] = ()) -> solids.Cylinder:
        return solids.Cylinder(np.asarray(self.centre, dtype=float), self.radius, self.length, "xyz".index(self.axis),
                               open_caps)


def check_polygon(vertices: list[list[float]], where: str, dim: int) -> None:
    """At least three vertices of two coordinates, enclosing an area."""
    if dim != 2:
        raise ConfigError(f"{where}: polygons bound 2D solids (scene.dimension = {dim}); use a surface mesh in 3D")
    if len(vertices) < 3 or any(len(v) != 2 for v in vertices):
        raise ConfigError(f"{where}: needs at least three vertices of 2 coordinates")
    a = np.asarray(vertices, dtype=float)
    b = np.roll(a, -1, axis=0)
    if abs(np.sum(a[:, 0] * b[:, 1] - b[:, 0] * a[:, 1])) == 0.0:
        raise ConfigError(f"{where}: the vertices enclose no area")


def found_file(name: str, base: Path) -> str:
    """The absolute path of a file a config names relative to its folder ``base``: the resolved
    config (the run folder's config.yaml) then names the same file wherever it is read from."""
    return os.path.abspath(base / name)


def check_surface(path: str, where: str, dim: int) -> None:
    """A mesh bounds a 3D solid, and its file reads as a closed surface."""
    if dim != 3:
        raise ConfigError(f"{where}: meshes bound 3D solids (scene.dimension = {dim})")
    try:
        load_surface(path)
    except GeometryFileError as exc:
        raise ConfigError(f"{where}: {exc}") from None


def check_points(path: str, where: str, dim: int) -> None:
    """A point file reads, with points of the scene's dimension."""
    try:
        loaded = load_points(path)
    except GeometryFileError as exc:
        raise ConfigError(f"{where}: {exc}") from None
    if loaded.shape[1] != dim:
        raise ConfigError(f"{where}: {path}: its points have {loaded.shape[1]} coordinates (scene.dimension = {dim})")


class Keyed(Strict):
    """An entry of a keyed union (``sphfw.scene.union``): its ``key`` names the field that holds
    its shape; ``check_shape`` checks that field against the scene (``where`` ends at it)."""

    key: ClassVar[str]
    summary: ClassVar[str]
    retired: ClassVar[dict[str, Any]] = {}
    """Keys this shape does not have that a resolved config of an earlier version wrote for it,
    with the value it wrote (every other shape's key as null besides)."""

    @model_validator(mode="before")
    @classmethod
    def _earlier_spelling(cls, value: Any) -> Any:
        """Read a resolved config (a run folder's config.yaml) written before each shape had a
        model of its own: drop the nulls and defaults it gave keys this shape does not have."""
        if not isinstance(value, dict):
            return value
        return {key: item for key, item in value.items()
                if key in cls.model_fields or not (item is None or cls.retired.get(key, object()) == item)}

    def check_shape(self, where: str, dim: int, base: Path) -> None:
        raise NotImplementedError

    def solid(self) -> solids.SolidBody:
        """The solid body the shape is, for the keys that give one."""
        raise NotImplementedError


class SphereKeyed(Keyed):
    key: ClassVar[str] = "sphere"
    summary: ClassVar[str] = "a ball or disc"
    sphere: Sphere

    def check_shape(self, where: str, dim: int, base: Path) -> None:
        self.sphere.check(where, dim)

    def solid(self) -> solids.SolidBody:
        return self.sphere.solid()


class CylinderKeyed(Keyed):
    key: ClassVar[str] = "cylinder"
    summary: ClassVar[str] = "3D"
    cylinder: Cylinder

    def check_shape(self, where: str, dim: int, base: Path) -> None:
        self.cylinder.check(where, dim)

    def solid(self) -> solids.SolidBody:
        return self.cylinder.solid()


class SurfaceKeyed(Keyed):
    key: ClassVar[str] = "surface"
    summary: ClassVar[str] = "a mesh file, 3D"
    surface: str

    def check_shape(self, where: str, dim: int, base: Path) -> None:
        if dim == 3:
            self.surface = found_file(self.surface, base)
        check_surface(self.surface, where, dim)

    def solid(self) -> solids.SolidBody:
        return solids.Surface(load_surface(self.surface))


class PolygonKeyed(Keyed):
    key: ClassVar[str] = "polygon"
    summary: ClassVar[str] = "2D"
    polygon: list[list[float]]

    def check_shape(self, where: str, dim: int, base: Path) -> None:
        check_polygon(self.polygon, where, dim)

    def solid(self) -> solids.SolidBody:
        return solids.Polygon(np.asarray(self.polygon, dtype=float))


class PointsKeyed(Keyed):
    key: ClassVar[str] = "points"
    summary: ClassVar[str] = "a file of positions"
    points: str

    def check_shape(self, where: str, dim: int, base: Path) -> None:
        self.points = found_file(self.points, base)
        check_points(self.points, where, dim)

    def point_set(self, spacing: float = 0.0) -> geometry.PointSet:
        return geometry.PointSet(load_points(self.points), spacing)
