"""The walls of a scene (``scene.walls``): one model per shape, chosen by its key, each with
the keys that apply to it (``open`` for boxes, obstacles and cylinders, ``side`` for polylines)
and the ones every wall has: rows, a fixed velocity or a prescribed motion."""
from __future__ import annotations

from pathlib import Path
from typing import Any, ClassVar, Literal

import numpy as np
from pydantic import Field

from ..errors import ConfigError
from . import geometry, solids
from .shapes import (
    POINTS_DESCRIPTION,
    POLYGON_DESCRIPTION,
    SURFACE_DESCRIPTION,
    Box,
    Cylinder,
    CylinderKeyed,
    Keyed,
    Plane,
    PointsKeyed,
    PolygonKeyed,
    Sphere,
    SphereKeyed,
    SurfaceKeyed,
)
from .union import keyed_union

Side = Literal["left", "right", "bottom", "top", "back", "front"]


class WallEntry(Keyed):
    """Walls around the box ``inner`` (``layers`` rows of boundary particles outside it), inside
    a solid in the fluid (the box ``obstacle``, a ``sphere``, a ``cylinder``, a ``polygon`` or the
    closed mesh of a ``surface`` file: the rows lie inside it), along a 2D ``polyline`` (the rows
    on its ``side``), under a 3D ``plane`` rectangle, or read from a ``points`` file."""

    layers: int = Field(3, ge=1, le=10, json_schema_extra={"unit": "1"}, description="rows of boundary particles")
    velocity: list[float] | None = Field(
        None, json_schema_extra={"unit": "m/s"},
        description="velocity of the wall (m/s), e.g. a lid or a moving plate: its particles carry it "
        "into the pair terms (no-slip viscosity) but keep their positions; default at rest"
    )
    motion: str | dict[str, Any] | None = Field(
        None, json_schema_extra={"unit": "-"},
        description="a prescribed motion, a wall_motion plugin (a name, or a mapping of name and parameters): the "
                    "wall moves (a piston, a wave maker); default fixed")

    def check(self, where: str, dim: int, base: Path) -> None:
        """The entry against the scene (``where`` ends at the entry)."""
        if self.velocity is not None and len(self.velocity) != dim:
            raise ConfigError(f"{where}.velocity: needs {dim} components (scene.dimension = {dim})")
        if self.velocity is not None and self.motion is not None:
            raise ConfigError(f"{where}: give either velocity (a wall that keeps its place) or motion (a wall that moves)")
        self.check_shape(f"{where}.{self.key}", dim, base)

    def wall(self) -> geometry.Wall:
        """The entry's geometry (a solid's rows inside it by default)."""
        return self.solid()


def _check_box_sides(open_sides: list[Side] | None, where: str, dim: int, solid: bool) -> None:
    names = [side for pair in geometry.side_names(dim) for side in pair]
    bad = [s for s in open_sides or () if s not in names]
    if bad:
        raise ConfigError(f"{where}.open: {bad} are not sides of a {dim}D box")
    if solid and set(names) <= set(open_sides or ()):
        raise ConfigError(f"{where}.open: an obstacle needs at least one closed face")


class BoxWallEntry(WallEntry):
    key: ClassVar[str] = "inner"
    summary: ClassVar[str] = "a box"
    inner: Box = Field(description="the box the walls enclose (m)")
    open: list[Side] | None = Field(None, json_schema_extra={"unit": "-"},
                                    description="sides without a wall; default [top]")

    def check_shape(self, where: str, dim: int, base: Path) -> None:
        self.inner.check(where, dim)
        _check_box_sides(self.open, where.rpartition(".")[0], dim, solid=False)

    def wall(self) -> geometry.Wall:
        return geometry.BoxWall(*self.inner.corners(), tuple(["top"] if self.open is None else self.open))


class ObstacleEntry(WallEntry):
    key: ClassVar[str] = "obstacle"
    summary: ClassVar[str] = "a solid box"
    obstacle: Box = Field(description="a solid box in the fluid (m), e.g. an obstacle in a tank; the rows lie inside it")
    open: list[Side] | None = Field(None, json_schema_extra={"unit": "-"},
                                    description="faces without a wall; default none (e.g. the bottom of one standing "
                                                "on a floor)")

    def check_shape(self, where: str, dim: int, base: Path) -> None:
        self.obstacle.check(where, dim)
        _check_box_sides(self.open, where.rpartition(".")[0], dim, solid=True)

    def wall(self) -> geometry.Wall:
        return solids.ObstacleWall(*self.obstacle.corners(), tuple(self.open or ()))


class SphereWallEntry(SphereKeyed, WallEntry):
    sphere: Sphere = Field(description="a solid ball (3D) or disc (2D) in the fluid (m); the rows lie inside it")


class CylinderWallEntry(CylinderKeyed, WallEntry):
    cylinder: Cylinder = Field(description="a solid cylinder in the fluid (m, 3D), e.g. a pile; the rows lie inside it")
    open: list[Side] | None = Field(None, json_schema_extra={"unit": "-"},
                                    description="end caps without a wall; default none (the sides along its axis)")

    def check_shape(self, where: str, dim: int, base: Path) -> None:
        super().check_shape(where, dim, base)
        caps = self.cylinder.caps()
        bad = [s for s in self.open or () if s not in caps]
        if bad:
            raise ConfigError(f"{where.rpartition('.')[0]}.open: {bad} are not end caps of a cylinder along "
                              f"{self.cylinder.axis} (its caps: {', '.join(caps)})")

    def wall(self) -> geometry.Wall:
        return self.cylinder.solid(tuple(self.open or ()))


class SurfaceWallEntry(SurfaceKeyed, WallEntry):
    surface: str = Field(json_schema_extra={"unit": "-"},
                         description=f"the solid inside {SURFACE_DESCRIPTION}, in the fluid (3D); the rows lie inside it")


class PolygonWallEntry(PolygonKeyed, WallEntry):
    polygon: list[list[float]] = Field(
        json_schema_extra={"unit": "m"},
        description=f"the solid inside {POLYGON_DESCRIPTION}, e.g. a sea wall or a breakwater; the rows lie inside it")


class PointsWallEntry(PointsKeyed, WallEntry):
    points: str = Field(json_schema_extra={"unit": "-"},
                        description=f"{POINTS_DESCRIPTION}: the wall particles as they are (layers is ignored; no "
                                    "mirror images)")

    def wall(self) -> geometry.Wall:
        return self.point_set()


class PolylineWallEntry(WallEntry):
    key: ClassVar[str] = "polyline"
    summary: ClassVar[str] = "2D"
    polyline: list[list[float]] = Field(
        json_schema_extra={"unit": "m"},
        description="2D: the vertices (m) of a wall line, e.g. a sloping beach; the walls lie on its side")
    side: Literal["left", "right"] | None = Field(
        None, json_schema_extra={"unit": "-"},
        description="the side of the walking direction (first vertex to last) the walls lie on; default right")

    def check_shape(self, where: str, dim: int, base: Path) -> None:
        if dim != 2:
            raise ConfigError(f"{where}: polylines are 2D walls (scene.dimension = {dim}); use inner boxes")
        if len(self.polyline) < 2 or any(len(v) != 2 for v in self.polyline):
            raise ConfigError(f"{where}: needs at least two vertices of 2 coordinates")
        if np.any(np.sqrt((np.diff(np.asarray(self.polyline, dtype=float), axis=0) ** 2).sum(axis=1)) <= 0.0):
            raise ConfigError(f"{where}: two consecutive vertices coincide")

    def wall(self) -> geometry.Wall:
        return geometry.PolylineWall(np.asarray(self.polyline, dtype=float), self.side or "right")


class PlaneWallEntry(WallEntry):
    key: ClassVar[str] = "plane"
    summary: ClassVar[str] = "a 3D rectangle"
    plane: Plane = Field(description="3D: a rectangle of wall, e.g. a sloping floor; the rows lie behind it")

    def check_shape(self, where: str, dim: int, base: Path) -> None:
        self.plane.check(where, dim)

    def wall(self) -> geometry.Wall:
        return geometry.PlaneWall(np.asarray(self.plane.corner, dtype=float), np.asarray(self.plane.edges, dtype=float))


WALLS: list[type[WallEntry]] = [BoxWallEntry, ObstacleEntry, SphereWallEntry, CylinderWallEntry, SurfaceWallEntry,
                                PolygonWallEntry, PointsWallEntry, PolylineWallEntry, PlaneWallEntry]
Wall = keyed_union(WALLS, "a wall entry")  # type: ignore[arg-type]
"""One ``scene.walls`` entry: the wall model its shape key names."""
