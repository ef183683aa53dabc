"""Configuration: YAML (safe loader only) validated by pydantic, with layered defaults.

A config names a scene (geometry, fluid, walls), one plugin per family under ``physics`` and
the run and output settings. Each plugin section is validated by that plugin's own parameter
model; unknown keys are errors everywhere. ``--set dotted.key=value`` overrides are applied to
the raw YAML before validation, so they are checked like the file itself.
"""
from __future__ import annotations

import copy
import difflib
import math
import os
import re
import sys
import types
import typing
from dataclasses import dataclass, field
from pathlib import Path, PurePath
from typing import Any, Literal

import numpy as np
import yaml
from pydantic import BaseModel, Field, ValidationError, field_validator

from . import geometry
from .errors import ConfigError
from .materials import MaterialEnergy, MaterialEOS
from .models import StrictModel
from .plugin import AbsorptionPlugin, EnergyPlugin, EOSPlugin, Plugin, WallMotionPlugin
from .registry import FAMILIES, Registry, get_registry

DEFAULT_PLUGINS: dict[str, str] = {
    "kernel": "cubic_spline",
    "density": "continuity",
    "density_diffusion": "none",
    "density_reinitialisation": "none",
    "smoothing_length": "constant",
    "eos": "tait",
    "energy": "none",
    "heat_conduction": "none",
    "pressure_gradient": "symmetric",
    "tensile_correction": "none",
    "viscosity": "monaghan_artificial",
    "position_correction": "none",
    "boundary": "dynamic_particles",
    "kernel_correction": "none",
    "integrator": "symplectic",
    "timestep": "cfl",
    "neighbour_search": "cell_list",
    "initial_condition": "rest",
}
"""The scheme used for a family the config leaves out (referenced by name only)."""

Side = Literal["left", "right", "bottom", "top", "back", "front"]


class Strict(StrictModel):
    pass


class Box(Strict):
    """An axis-aligned box [lower, upper] (m), one entry per dimension."""

    lower: list[float] = Field(json_schema_extra={"unit": "m"}, description="lower corner (m)")
    upper: list[float] = Field(json_schema_extra={"unit": "m"}, description="upper corner (m)")


class Plane(Strict):
    """A 3D rectangle corner + s u + t v (0 <= s, t <= 1), u and v perpendicular; the fluid is on
    the side u x v points to, the wall rows behind it."""

    corner: list[float] = Field(json_schema_extra={"unit": "m"}, description="a corner of the rectangle (m)")
    edges: list[list[float]] = Field(json_schema_extra={"unit": "m"},
                                     description="[u, v]: the two edges from the corner (m), perpendicular; "
                                                 "u x v points into the fluid (u along x, v along y: a floor)")


class Sphere(Strict):
    """A ball (3D) or a disc (2D)."""

    centre: list[float] = Field(json_schema_extra={"unit": "m"}, description="centre (m), one entry per dimension")
    radius: float = Field(gt=0, json_schema_extra={"unit": "m"}, description="radius (m)")

    def solid(self) -> geometry.Sphere:
        return geometry.Sphere(np.asarray(self.centre, dtype=float), self.radius)


class Cylinder(Strict):
    """A circular cylinder along a coordinate axis, with flat end caps (3D)."""

    centre: list[float] = Field(json_schema_extra={"unit": "m"}, description="the middle of its axis (m), 3 coordinates")
    radius: float = Field(gt=0, json_schema_extra={"unit": "m"}, description="radius (m)")
    length: float = Field(gt=0, json_schema_extra={"unit": "m"}, description="length along the axis, cap to cap (m)")
    axis: Literal["x", "y", "z"] = Field("z", json_schema_extra={"unit": "-"}, description="the axis it lies along")

    def solid(self, open_caps: tuple[str, ...] = ()) -> geometry.Cylinder:
        return geometry.Cylinder(np.asarray(self.centre, dtype=float), self.radius, self.length, "xyz".index(self.axis),
                                 open_caps)


SURFACE_DESCRIPTION = ("a closed triangle mesh file (STL, OBJ, PLY or OFF; m), relative to the config's folder "
                       "(needs pip install 'sphfw[stl]')")
POLYGON_DESCRIPTION = "the vertices (m) of a closed polygon, the last joined to the first (2D)"
POINTS_DESCRIPTION = ("a file of particle positions (m), relative to the config's folder: .npy of shape (N, D), or "
                      "CSV with a header naming the columns x, y (2D) and z (3D)")


class FluidBlock(Strict):
    """A region of fluid particles with its own initial state if given: a box (or the ellipsoid
    inscribed in it), a sphere, a cylinder, a closed mesh (each on a lattice of spacing dx) or a
    file of particle positions."""

    box: Box | None = Field(None, description="a box filled with fluid particles on a lattice of spacing dx")
    shape: Literal["box", "ellipsoid"] = Field(
        "box", json_schema_extra={"unit": "-"},
        description="box: fill the whole box, or only the ellipse (2D) or ellipsoid (3D) inscribed in it: a drop")
    sphere: Sphere | None = Field(None, description="or a ball (3D) or disc (2D) of fluid (m)")
    cylinder: Cylinder | None = Field(None, description="or a cylinder of fluid (m, 3D)")
    surface: str | None = Field(None, json_schema_extra={"unit": "-"},
                                description=f"or the solid inside {SURFACE_DESCRIPTION}, filled on the lattice (3D)")
    points: str | None = Field(None, json_schema_extra={"unit": "-"},
                               description=f"or {POINTS_DESCRIPTION}; each particle owns a cell of dx")
    polygon: list[list[float]] | None = Field(None, json_schema_extra={"unit": "m"},
                                              description=f"or {POLYGON_DESCRIPTION}, filled on the lattice")
    dx: float | None = Field(None, gt=0, json_schema_extra={"unit": "m"},
                             description="particle spacing in this block (m); default scene.dx")
    density: float | None = Field(None, gt=0, json_schema_extra={"unit": "kg/m^3"},
                                  description="initial density (kg/m^3); default scene.rho0")
    pressure: float | None = Field(
        None, json_schema_extra={"unit": "Pa"},
        description="initial pressure above the background (Pa); sets the density (barotropic EOS) "
        "or the internal energy (EOS of state p(rho, e)); default from scene.hydrostatic_start"
    )
    velocity: list[float] | None = Field(None, json_schema_extra={"unit": "m/s"},
                                         description="initial velocity (m/s); default at rest")
    material: str | None = Field(None, json_schema_extra={"unit": "-"},
                                 description="name of a scene.materials entry; default the scene's own fluid "
                                             "(scene.rho0, physics.eos)")

    def region(self, dx: float) -> geometry.Region:
        """The block's geometry, its particles at spacing ``dx`` (checked: exactly one region given)."""
        if self.box is not None:
            return geometry.BoxRegion(np.asarray(self.box.lower, dtype=float), np.asarray(self.box.upper, dtype=float),
                                      self.shape)
        if self.sphere is not None:
            return self.sphere.solid()
        if self.cylinder is not None:
            return self.cylinder.solid()
        if self.surface is not None:
            return geometry.Surface(geometry.load_surface(self.surface))
        if self.polygon is not None:
            return geometry.Polygon(np.asarray(self.polygon, dtype=float))
        assert self.points is not None
        return geometry.PointSet(geometry.load_points(self.points), dx)


class Material(Strict):
    """A further fluid of the scene: its reference density, equation of state and energy equation."""

    rho0: float = Field(gt=0, json_schema_extra={"unit": "kg/m^3"}, description="reference density (kg/m^3)")
    eos: str | dict[str, Any] | None = Field(
        None, json_schema_extra={"unit": "-"},
        description="its equation of state (a plugin name or section, as physics.eos); default physics.eos")
    energy: str | dict[str, Any] | None = Field(
        None, json_schema_extra={"unit": "-"},
        description="its energy equation (a plugin name or section, as physics.energy; none: its particles "
                    "evolve no internal energy); default physics.energy")


REGION_KINDS = ("box", "sphere", "cylinder", "surface", "polygon", "points")
"""The keys of a ``scene.fluid`` block that give its geometry, exactly one per block."""
WALL_KINDS = ("inner", "obstacle", "sphere", "cylinder", "surface", "polygon", "points", "polyline", "plane")
"""The keys of a ``scene.walls`` entry that give its geometry, exactly one per entry."""


class Tank(Strict):
    """Walls around the box ``inner`` (``layers`` rows of boundary particles outside it), inside
    a solid in the fluid (the box ``obstacle``, a ``sphere``, a ``cylinder`` or the closed mesh of
    a ``surface`` file: the rows lie inside it), along a 2D ``polyline`` (the rows on its
    ``side``), under a 3D ``plane`` rectangle, or read from a ``points`` file."""

    inner: Box | None = Field(None, description="the box the walls enclose (m); or give one of the other shapes")
    polyline: list[list[float]] | None = Field(
        None, json_schema_extra={"unit": "m"},
        description="2D: the vertices (m) of a wall line, e.g. a sloping beach; the walls lie on its side")
    side: Literal["left", "right"] | None = Field(
        None, json_schema_extra={"unit": "-"},
        description="polyline: the side of the walking direction (first vertex to last) the walls lie on; "
                    "default right")
    plane: Plane | None = Field(None, description="3D: a rectangle of wall, e.g. a sloping floor; the rows lie behind it")
    obstacle: Box | None = Field(None, description="a solid box in the fluid (m), e.g. an obstacle in a tank; the rows "
                                                   "lie inside it")
    sphere: Sphere | None = Field(None, description="a solid ball (3D) or disc (2D) in the fluid (m); the rows lie "
                                                    "inside it")
    cylinder: Cylinder | None = Field(None, description="a solid cylinder in the fluid (m, 3D), e.g. a pile; the rows "
                                                        "lie inside it")
    surface: str | None = Field(None, json_schema_extra={"unit": "-"},
                                description=f"the solid inside {SURFACE_DESCRIPTION}, in the fluid (3D); the rows lie "
                                            "inside it")
    polygon: list[list[float]] | None = Field(
        None, json_schema_extra={"unit": "m"},
        description=f"the solid inside {POLYGON_DESCRIPTION}, e.g. a sea wall or a breakwater; the rows lie inside it")
    points: str | None = Field(None, json_schema_extra={"unit": "-"},
                               description=f"{POINTS_DESCRIPTION}: the wall particles as they are (layers is ignored; "
                                           "no mirror images)")
    layers: int = Field(3, ge=1, le=10, json_schema_extra={"unit": "1"}, description="rows of boundary particles")
    open: list[Side] | None = Field(
        None, json_schema_extra={"unit": "-"},
        description="box: sides without a wall (default [top]); obstacle: faces without a wall (default none; e.g. "
                    "the bottom of one standing on a floor); cylinder: end caps without a wall (default none; the "
                    "sides along its axis)")
    velocity: list[float] | None = Field(
        None, json_schema_extra={"unit": "m/s"},
        description="velocity of the wall (m/s), e.g. a lid or a moving plate: its particles carry it "
        "into the pair terms (no-slip viscosity) but keep their positions; default at rest"
    )
    motion: str | dict[str, Any] | None = Field(
        None, json_schema_extra={"unit": "-"},
        description="a prescribed motion, a wall_motion plugin (a name, or a mapping of name and parameters): the "
                    "wall moves (a piston, a wave maker); default fixed")

    def kind(self) -> str:
        """The geometry key given (the first, if a config gives several: validation refuses it)."""
        return next((name for name in WALL_KINDS if getattr(self, name) is not None), "inner")

    def shape(self) -> geometry.Wall:
        """The wall's geometry (checked: exactly one of the ``WALL_KINDS`` is given)."""
        solid_faces = tuple(self.open or ())  # a solid's default: every face closed
        if self.obstacle is not None:
            return geometry.ObstacleWall(np.asarray(self.obstacle.lower, dtype=float),
                                         np.asarray(self.obstacle.upper, dtype=float), solid_faces)
        if self.inner is not None:
            return geometry.BoxWall(np.asarray(self.inner.lower, dtype=float), np.asarray(self.inner.upper, dtype=float),
                                    tuple(["top"] if self.open is None else self.open))
        if self.sphere is not None:
            return self.sphere.solid()
        if self.cylinder is not None:
            return self.cylinder.solid(solid_faces)
        if self.surface is not None:
            return geometry.Surface(geometry.load_surface(self.surface))
        if self.polygon is not None:
            return geometry.Polygon(np.asarray(self.polygon, dtype=float))
        if self.points is not None:
            return geometry.PointSet(geometry.load_points(self.points))
        if self.plane is not None:
            return geometry.PlaneWall(np.asarray(self.plane.corner, dtype=float), np.asarray(self.plane.edges, dtype=float))
        return geometry.PolylineWall(np.asarray(self.polyline, dtype=float), self.side or "right")


class Domain(Strict):
    """The region particles may occupy. Along a periodic axis a particle leaving at one side
    re-enters at the other; along the others a particle leaving the domain is taken out of the
    computation (counted in the diagnostics as ``particles_outside``)."""

    lower: list[float] = Field(json_schema_extra={"unit": "m"}, description="lower corner (m)")
    upper: list[float] = Field(json_schema_extra={"unit": "m"}, description="upper corner (m)")
    periodic: list[bool] = Field(default_factory=list, json_schema_extra={"unit": "-"},
                                 description="per axis: periodic or not; default none")


class Scene(Strict):
    dimension: Literal[1, 2, 3] = Field(json_schema_extra={"unit": "1"}, description="spatial dimension")
    dx: float = Field(gt=0, json_schema_extra={"unit": "m"}, description="initial particle spacing (m)")
    rho0: float = Field(1000.0, gt=0, json_schema_extra={"unit": "kg/m^3"},
                        description="reference density of the fluid (kg/m^3)")
    gravity: list[float] | None = Field(None, json_schema_extra={"unit": "m/s^2"},
                                        description="body acceleration (m/s^2); zero if omitted")
    fluid: list[FluidBlock] = Field(min_length=1, description="fluid regions")
    materials: dict[str, Material] = Field(
        default_factory=dict,
        description="further fluids by name, besides the scene's own (scene.rho0, physics.eos), which the walls "
                    "are made of; a fluid block picks one with its material key")
    walls: list[Tank] = Field(default_factory=list, description="wall regions")
    absorption: list[str | dict[str, Any]] = Field(
        default_factory=list, json_schema_extra={"unit": "-"},
        description="wave absorbers, absorption plugins (a name, or a mapping of name and parameters) acting on "
                    "the fluid after each step, e.g. a damping zone at the end of a flume; default none")
    domain: Domain | None = Field(None, description="bounded or periodic domain; default unbounded")
    max_particles: int = Field(
        10_000_000, ge=1, json_schema_extra={"unit": "1"},
        description="refuse scenes with more particles than this (a typo in dx must not exhaust memory); it can "
                    "lower, never raise, the runner's limit (SPHFW_MAX_PARTICLES or sphfw run --max-particles, "
                    "default 10^7)"
    )
    hydrostatic_start: bool = Field(
        True,
        json_schema_extra={"unit": "-"},
        description="start at the hydrostatic pressure rho0 |g| depth below the fluid surface over each "
        "particle (the highest block top above it; beside every block, the nearest blocks'); "
        "(with summation density the first kernel sum then sets the density)",
    )

    def fluid_regions(self) -> list[geometry.Region]:
        """Each fluid block's geometry, at the block's own spacing."""
        return [block.region(block.dx or self.dx) for block in self.fluid]


Action = Literal["fail", "warn", "off"]


class Check(Strict):
    action: Action = Field(json_schema_extra={"unit": "-"},
                           description="fail: stop the run (exit code 3); warn: log it once and go on; off")

    @field_validator("action", mode="before")
    @classmethod
    def _unquoted_off(cls, value: Any) -> Any:
        """YAML 1.1 reads an unquoted ``off`` as False: take it as meant."""
        return "off" if value is False else value


class FiniteCheck(Check):
    """NaN or Inf in any evolved field (positions, velocities, densities, energies, ...)."""

    action: Action = Field("fail", json_schema_extra={"unit": "-"})


class DensityCheck(Check):
    """A fluid density outside [lowest, highest] rho0; for weakly compressible EOS only (a gas's
    density is free to change). The low default sits below any particle's own kernel
    contribution m W(0) (0.12-0.31 rho0 for the kernels here at h >= dx): summation density
    gives about that to a splash particle alone, and less means the density field is broken;
    a compression of 50 % is far beyond any weakly compressible flow (Tait, gamma = 7: p = 16 B)."""

    action: Action = Field("fail", json_schema_extra={"unit": "-"})
    lowest: float = Field(0.1, gt=0, lt=1, json_schema_extra={"unit": "1"}, description="smallest rho / rho0 allowed")
    highest: float = Field(1.5, gt=1, json_schema_extra={"unit": "1"}, description="largest rho / rho0 allowed")


class MachCheck(Check):
    """max |v| / c over the fluid above the weakly compressible limit: density errors grow as
    Ma^2 (Monaghan 1994: Ma <= 0.1 keeps them near 1 %). Warns above ``warn_above``, acts above
    ``fail_above``; for weakly compressible EOS only."""

    action: Action = Field("fail", json_schema_extra={"unit": "-"})
    warn_above: float = Field(0.1, gt=0, json_schema_extra={"unit": "1"}, description="Mach number that warns")
    fail_above: float = Field(0.5, gt=0, json_schema_extra={"unit": "1"},
                              description="Mach number the action applies to")


class DomainCheck(Check):
    """Fluid particles leaving a bounded domain (they are taken out of the run)."""

    action: Action = Field("warn", json_schema_extra={"unit": "-"})


class LeakageCheck(Check):
    """Fluid particles inside or behind a wall (checked at each output, with the leakage count)."""

    action: Action = Field("warn", json_schema_extra={"unit": "-"})


class EnergyCheck(Check):
    """Growth of the total energy (kinetic + gravitational + internal) above its start by more
    than ``growth`` of the start's energy scale (kinetic + gravitational above the lowest fluid
    particle + internal, all at t = 0): no scheme here injects energy, so growth is an
    instability. Off by default in scenes whose walls move or have a prescribed velocity (they
    do work on the fluid)."""

    action: Action | None = Field(None, json_schema_extra={"unit": "-"},
                                  description="default warn, off when a wall moves")
    growth: float = Field(0.1, gt=0, json_schema_extra={"unit": "1"},
                          description="largest growth allowed, a fraction of the start's energy scale")


class ClumpingCheck(Check):
    """Two particles closer than ``fraction`` dx (tensile instability, a wall penetration)."""

    action: Action = Field("warn", json_schema_extra={"unit": "-"})
    fraction: float = Field(0.1, gt=0, lt=1, json_schema_extra={"unit": "1"},
                            description="smallest pair distance allowed, in dx")


class NeighboursCheck(Check):
    """Smoothing lengths or neighbour counts far outside the start's range: a fluid particle's h
    above ``h_ratio`` times the largest of the start or below the smallest over ``h_ratio`` (the
    start's h as the particles' spacing gives it, h_factor (m / rho)^(1/D) with the first
    evaluation's density: each block's h_factor dx inside it, up to 2^(1/D) times that at a free
    end; not what a wrong smoothing length made of h in that evaluation); a fluid particle with
    more than ``neighbour_ratio`` times the start's largest neighbour count, or the fluid's mean
    count below the start's mean over ``neighbour_ratio``. Such a run computes garbage: its
    kernel sums average over the whole scene or over nothing (a scene rho0 of 1000 with gas
    blocks near 0.5 gave h of 2 m, then 30 m, issue 35).

    The defaults leave what a sound run does far inside: a variable h stays below its h_max
    (by default 4^(1/D) times the start's largest h, ``physics.smoothing_length``) and shrinks
    by (rho/rho_start)^(1/D), at most 6 for a 1D strong shock at gamma = 1.4, (gamma+1)/(gamma-1);
    with a constant h the neighbour count grows with the density, 1.5 times at the density
    check's limit in water, 6 times in that shock (a mean falls only where most of the fluid
    thins out: splashes and free ends are a few particles). No shipped config comes within a
    factor 2 of them (docs/validation.md)."""

    action: Action = Field("fail", json_schema_extra={"unit": "-"})
    h_ratio: float = Field(10.0, gt=1, json_schema_extra={"unit": "1"},
                           description="how far h may leave the start's fluid range [min h, max h], as a factor")
    neighbour_ratio: float = Field(
        10.0, gt=1, json_schema_extra={"unit": "1"},
        description="largest neighbour count allowed, in multiples of the start's largest; smallest mean count "
                    "allowed, as the start's mean over this")


class HealthSettings(Strict):
    """Checks run on the state after every step (sphfw/health.py); exit code 3 when one fails."""

    finite: FiniteCheck = Field(default_factory=FiniteCheck)
    density: DensityCheck = Field(default_factory=DensityCheck)
    mach: MachCheck = Field(default_factory=MachCheck)
    domain: DomainCheck = Field(default_factory=DomainCheck)
    leakage: LeakageCheck = Field(default_factory=LeakageCheck)
    energy: EnergyCheck = Field(default_factory=EnergyCheck)
    clumping: ClumpingCheck = Field(default_factory=ClumpingCheck)
    neighbours: NeighboursCheck = Field(default_factory=NeighboursCheck)


class RunSettings(Strict):
    t_end: float = Field(gt=0, json_schema_extra={"unit": "s"}, description="simulated end time (s)")
    max_steps: int | None = Field(None, ge=1, json_schema_extra={"unit": "1"}, description="stop after this many steps")
    progress: bool = Field(True, json_schema_extra={"unit": "-"}, description="show a progress bar on stderr")
    parallel: Literal["auto", "always", "never"] = Field(
        "auto", json_schema_extra={"unit": "-"},
        description="compile the passes for numba's threads: always, never (serial loops, a third to a half of "
                    "the compilation time), or auto: when numba has more than one thread (threads paid 1.3 times "
                    "from 518 particles on, benchmarks/parallel_threshold.py)")
    neighbour_skin: float = Field(
        0.1, gt=0, le=1, json_schema_extra={"unit": "1"},
        description="Verlet-list skin as a fraction of the kernel support radius"
    )
    min_dt_fraction: float = Field(
        1e-3, gt=0, lt=1, json_schema_extra={"unit": "1"},
        description="stop as unstable when dt falls below this fraction of the first dt"
    )
    checkpoint_minutes: float | None = Field(
        10.0, ge=0, json_schema_extra={"unit": "min"},
        description="wall-clock minutes between checkpoints a stopped run resumes from "
        "(sphfw run CONFIG --resume OUT); each is taken at the next re-sort step (every 20 steps), 0 takes one "
        "there every time, null none (SIGINT and SIGTERM still write one)"
    )
    health: HealthSettings = Field(default_factory=HealthSettings,
                                   description="checks of the state after every step (exit code 3 when one fails)")


class ProbeLine(Strict):
    """Points evenly spaced from ``start`` to ``end``, both included."""

    start: list[float] = Field(json_schema_extra={"unit": "m"}, description="first point (m)")
    end: list[float] = Field(json_schema_extra={"unit": "m"}, description="last point (m)")
    points: int = Field(20, ge=2, le=10_000, json_schema_extra={"unit": "1"}, description="number of points")


class Probe(Strict):
    """A gauge sampled during the run into diagnostics.nc (sphfw.probes): fields at a point or
    along a line by Shepard-normalised kernel interpolation, the free-surface elevation along a
    vertical line, or the fluid volume beyond a plane (overtopping)."""

    measure: Literal["fields", "elevation", "volume"] = Field(
        "fields", json_schema_extra={"unit": "-"},
        description="fields: the fields at the point or along the line; elevation: a wave gauge, the height at "
                    "which the fluid's kernel sum, walking up the line from its start, first falls below 1/2 after "
                    "reaching it (NaN: dry); volume: the fluid volume on the normal's side of the plane through point, e.g. the "
                    "water that overtopped a sea wall")
    point: list[float] | None = Field(None, json_schema_extra={"unit": "m"}, description="the probe's position (m)")
    line: ProbeLine | None = Field(None, description="or a line of points")
    normal: list[float] | None = Field(None, json_schema_extra={"unit": "-"},
                                       description="volume: the normal of the plane through point; the fluid on its "
                                                   "side counts")
    fields: list[str] = Field(default_factory=lambda: ["p"], min_length=1, json_schema_extra={"unit": "-"},
                              description="particle fields to sample (p, rho, v, e, ...)")
    include_walls: bool | None = Field(
        None, json_schema_extra={"unit": "-"},
        description="let wall particles enter the interpolation; default: where the boundary plugin's walls take "
        "part in the kernel sums (their values are then the wall treatment's), not for force-only walls")


class OutputSettings(Strict):
    every: float = Field(gt=0, json_schema_extra={"unit": "s"}, description="simulated time between snapshots (s)")
    dir: str | None = Field(None, json_schema_extra={"unit": "-"},
                            description="output folder; default runs/<config name>")
    probes: dict[str, Probe] = Field(default_factory=dict, json_schema_extra={"unit": "-"},
                                     description="probes by name, sampled every probe_every into diagnostics.nc")
    probe_every: float | None = Field(None, gt=0, json_schema_extra={"unit": "s"},
                                      description="simulated time between probe samples (s); default output.every")
    max_snapshots: int = Field(
        10_000, ge=1, json_schema_extra={"unit": "1"},
        description="refuse a run whose output.every would write more snapshots than this (each is a file of every "
                    "particle); raise it to allow more")
    max_probe_samples: int = Field(
        1_000_000, ge=1, json_schema_extra={"unit": "1"},
        description="refuse a run whose probe_every would take more probe samples than this (they are kept in "
                    "memory until written to diagnostics.nc); raise it to allow more")

    @field_validator("dir")
    @classmethod
    def _relative_dir(cls, value: str | None) -> str | None:
        """A config names its output folder below the working directory only: a config from
        elsewhere must not write over /etc or ../../ (the command line's -o may go anywhere)."""
        if value is not None and (PurePath(value).is_absolute() or ".." in PurePath(value).parts or not value.strip()):
            raise ValueError("must be a relative path without '..' (use -o on the command line for any other folder)")
        return value

    @field_validator("probes")
    @classmethod
    def _probe_names(cls, value: dict[str, Probe]) -> dict[str, Probe]:
        bad = [name for name in value if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]{0,63}", name)]
        if bad:
            raise ValueError(f"probe names {bad} must be identifiers (letters, digits, _): they name variables")
        return value


class TopLevel(Strict):
    scene: Scene
    physics: dict[str, Any] = Field(default_factory=dict, json_schema_extra={"unit": "-"},
                                    description="one plugin section per family")
    run: RunSettings
    output: OutputSettings


@dataclass
class ResolvedConfig:
    """A validated config: the resolved dict (every default filled in) and the plugin objects."""

    data: dict[str, Any]
    scene: Scene
    run: RunSettings
    output: OutputSettings
    plugins: dict[str, Plugin]
    source: str
    wall_motions: dict[int, WallMotionPlugin] = field(default_factory=dict)
    """The motion plugin of each moving ``scene.walls`` entry, by its index."""
    absorbers: list[AbsorptionPlugin] = field(default_factory=list)
    """The plugins of ``scene.absorption``, in their order."""
    overrides: list[str] = field(default_factory=list)
    """The ``--set`` overrides applied to the file (a resume command repeats them)."""

    def to_yaml(self) -> str:
        return yaml.safe_dump(self.data, sort_keys=False, default_flow_style=None)


def _format_loc(loc: tuple[Any, ...] | list[Any]) -> str:
    return ".".join(str(part) for part in loc)


def _allowed_keys(model: type[BaseModel], loc: tuple[Any, ...]) -> list[str]:
    """Field names of the (nested) model that ``loc`` points into, for did-you-mean."""
    current: Any = model
    for part in loc:
        if isinstance(part, int):
            continue
        if not (isinstance(current, type) and issubclass(current, BaseModel)) or part not in current.model_fields:
            return []
        annotation = current.model_fields[part].annotation
        while typing.get_origin(annotation) in (list, typing.Union, types.UnionType):
            args = [a for a in typing.get_args(annotation) if a is not type(None)]
            annotation = args[0] if args else None
        current = annotation
    if isinstance(current, type) and issubclass(current, BaseModel):
        return list(current.model_fields)
    return []


def format_validation_error(exc: ValidationError, model: type[BaseModel], prefix: tuple[Any, ...], source: str) -> str:
    lines = []
    for err in exc.errors():
        loc = tuple(err["loc"])
        path = _format_loc(prefix + loc)
        if err["type"] == "extra_forbidden":
            allowed = _allowed_keys(model, loc[:-1])
            text = f"unknown key {loc[-1]!r}"
            close = difflib.get_close_matches(str(loc[-1]), allowed, n=1, cutoff=0.5)
            if close:
                text += f"; did you mean {close[0]!r}?"
            if allowed:
                text += f" (allowed: {', '.join(allowed)})"
        elif err["type"] == "missing":
            text = "required key is missing"
        else:
            text = f"{err['msg']} (got {err.get('input')!r})"
        lines.append(f"{source}: {path}: {text}")
    return "\n".join(lines)


MAX_CONFIG_BYTES = 1 << 20
"""A config file larger than this (1 MiB; the shipped ones are under 2 kB) is refused unread."""
MAX_CONFIG_NODES = 10_000
"""Values a config may hold once its aliases are expanded (the largest shipped config has 110): a
"billion laughs" file of nested aliases is a few hundred bytes that every later walk over it would
expand to 10^9 values, and a flat list of 500,000 numbers took 18 s and 550 MB to parse whole."""
MAX_CONFIG_DEPTH = 32
"""Nesting depth of mappings and lists (the deepest shipped config has 6)."""


def _check_size(node: Any, where: str) -> None:
    """Refuse a loaded YAML value nested deeper than MAX_CONFIG_DEPTH or with more than
    MAX_CONFIG_NODES values, counting each use of an alias (stops as soon as a limit is passed)."""
    count = 0
    stack: list[tuple[Any, int]] = [(node, 1)]
    while stack:
        value, depth = stack.pop()
        count += 1
        if count > MAX_CONFIG_NODES:
            raise ConfigError(f"{where}: more than {MAX_CONFIG_NODES} values (with aliases expanded); refused")
        if depth > MAX_CONFIG_DEPTH:
            raise ConfigError(f"{where}: nested deeper than {MAX_CONFIG_DEPTH} levels; refused")
        children = value.values() if isinstance(value, dict) else value if isinstance(value, list) else ()
        stack.extend((child, depth + 1) for child in children)


class _CountingLoader(yaml.SafeLoader):
    """PyYAML's safe loader that stops composing once a document holds more than MAX_CONFIG_NODES
    nodes, before the rest of an oversized file is parsed."""

    def __init__(self, stream: str, where: str) -> None:
        super().__init__(stream)
        self.where, self.nodes = where, 0

    def compose_node(self, parent: Any, index: Any) -> Any:
        self.nodes += 1
        if self.nodes > MAX_CONFIG_NODES:
            raise ConfigError(f"{self.where}: more than {MAX_CONFIG_NODES} values; refused")
        return super().compose_node(parent, index)


def safe_yaml(text: str, where: str) -> Any:
    """Parse YAML with the safe loader (plain data only, never objects), within the size limits;
    errors name ``where`` and the line."""
    loader = None
    try:
        loader = _CountingLoader(text, where)  # its reader refuses control characters at once
        data = loader.get_single_data()
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        at = f"line {mark.line + 1}, column {mark.column + 1}" if mark else "unknown position"
        raise ConfigError(f"{where}: malformed YAML at {at}: {exc.problem or exc}") from None
    except yaml.YAMLError as exc:
        raise ConfigError(f"{where}: malformed YAML: {exc}") from None
    except RecursionError:  # the parser recurses once per nesting level
        raise ConfigError(f"{where}: nested deeper than {MAX_CONFIG_DEPTH} levels; refused") from None
    except ValueError as exc:  # an integer of more digits than Python converts, a date that does not exist
        if "integer string conversion" in str(exc):
            raise ConfigError(f"{where}: an integer of more than {sys.get_int_max_str_digits():,} digits; "
                              "refused") from None
        raise ConfigError(f"{where}: a value YAML cannot read: {exc}") from None
    finally:
        if loader is not None:
            loader.dispose()
    _check_size(data, where)
    return data


def read_yaml(path: str | Path) -> dict[str, Any]:
    """Read a YAML mapping with the safe loader; errors name the file and the line."""
    path = Path(path)
    try:
        if path.stat().st_size > MAX_CONFIG_BYTES:
            raise ConfigError(f"{path}: larger than {MAX_CONFIG_BYTES >> 20} MiB; not a config")
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ConfigError(f"{path}: no such config file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError(f"{path}: cannot read config: {exc}") from None
    data = safe_yaml(text, str(path))
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: a config must be a YAML mapping with keys scene, physics, run, output")
    return data


def apply_overrides(data: dict[str, Any], overrides: list[str]) -> dict[str, Any]:
    """Apply ``dotted.key=value`` overrides; values are parsed as YAML scalars or lists."""
    data = copy.deepcopy(data)
    for item in overrides:
        key, sep, raw = item.partition("=")
        if not sep or not key.strip():
            raise ConfigError(f"--set {item!r}: expected dotted.key=value")
        try:
            value = safe_yaml(raw, f"--set {item!r}")
        except ConfigError:
            raise ConfigError(f"--set {item!r}: the value is not valid YAML or too large") from None
        parts = key.strip().split(".")
        node: Any = data
        for depth, part in enumerate(parts[:-1]):
            if isinstance(node, list) and part.isdigit() and int(part) < len(node):
                node = node[int(part)]
                continue
            if not isinstance(node, dict):
                raise ConfigError(f"--set {item!r}: {'.'.join(parts[:depth])} is not a mapping")
            if isinstance(node.get(part), str) and parts[0] == "physics":
                node[part] = {"name": node[part]}
            node = node.setdefault(part, {})
        last = parts[-1]
        if isinstance(node, list) and last.isdigit() and int(last) < len(node):
            node[int(last)] = value
        elif isinstance(node, dict):
            node[last] = value
        else:
            raise ConfigError(f"--set {item!r}: {'.'.join(parts[:-1])} is not a mapping")
    return data


def _check_scene_shapes(scene: Scene, source: str) -> None:
    dim = scene.dimension

    def check_box(box: Box, path: str) -> None:
        for corner in ("lower", "upper"):
            if len(getattr(box, corner)) != dim:
                raise ConfigError(f"{source}: {path}.{corner}: needs {dim} coordinates (scene.dimension = {dim})")
        if any(u <= lo for lo, u in zip(box.lower, box.upper)):
            raise ConfigError(f"{source}: {path}: upper must exceed lower in every coordinate")

    if scene.gravity is not None and len(scene.gravity) != dim:
        raise ConfigError(f"{source}: scene.gravity: needs {dim} components (scene.dimension = {dim})")
    base = Path(source).parent
    for k, block in enumerate(scene.fluid):
        where = f"{source}: scene.fluid.{k}"
        if sum(getattr(block, name) is not None for name in REGION_KINDS) != 1:
            raise ConfigError(f"{where}: give exactly one of box, sphere, cylinder, surface (a mesh file), polygon "
                              f"(2D) and points (a file of positions)")
        if block.box is not None:
            check_box(block.box, f"scene.fluid.{k}.box")
        elif block.shape != "box":
            raise ConfigError(f"{where}.shape: applies to a box")
        _check_solid(block, where, dim, base)
        if block.material is not None and block.material not in scene.materials:
            known = ", ".join(scene.materials) or "none: add them under scene.materials"
            raise ConfigError(f"{where}.material: unknown material {block.material!r} (materials: {known})")
        if block.velocity is not None and len(block.velocity) != dim:
            raise ConfigError(f"{where}.velocity: needs {dim} components (scene.dimension = {dim})")
    if scene.domain is not None:
        check_box(Box(lower=scene.domain.lower, upper=scene.domain.upper), "scene.domain")
        if scene.domain.periodic and len(scene.domain.periodic) != dim:
            raise ConfigError(f"{source}: scene.domain.periodic: needs {dim} entries (scene.dimension = {dim})")
    for k, tank in enumerate(scene.walls):
        where = f"{source}: scene.walls.{k}"
        _check_wall_velocity(tank, where, dim)
        if sum(getattr(tank, name) is not None for name in WALL_KINDS) != 1:
            raise ConfigError(f"{where}: give exactly one of inner (a box), obstacle (a solid box), sphere, cylinder, "
                              f"surface (a mesh file), polygon (2D), points (a file of positions), polyline (2D) and "
                              f"plane (3D)")
        if tank.polyline is not None:
            _check_polyline(tank, where, dim)
            continue
        if tank.plane is not None:
            _check_plane(tank, where, dim)
            continue
        if tank.inner is None and tank.obstacle is None:
            _check_solid(tank, where, dim, base)
            _check_open_caps(tank, where)
            continue
        box_key = "inner" if tank.inner is not None else "obstacle"
        check_box(tank.inner or tank.obstacle, f"scene.walls.{k}.{box_key}")
        names = [side for pair in geometry.side_names(dim) for side in pair]
        bad = [s for s in tank.open or () if s not in names]
        if bad:
            raise ConfigError(f"{where}.open: {bad} are not sides of a {dim}D box")
        if tank.obstacle is not None and set(names) <= set(tank.open or ()):
            raise ConfigError(f"{where}.open: an obstacle needs at least one closed face")


def _check_solid(owner: FluidBlock | Tank, where: str, dim: int, base: Path) -> None:
    """The sphere, cylinder, mesh file or point file of a fluid block or a wall entry: centres of
    the scene's dimension; a file found relative to ``base`` (the config's folder) and read, its
    absolute path put in place of the one given, so that the resolved config (the run folder's
    config.yaml) names the same file wherever it is read from."""
    if owner.sphere is not None and len(owner.sphere.centre) != dim:
        raise ConfigError(f"{where}.sphere.centre: needs {dim} coordinates (scene.dimension = {dim})")
    if owner.cylinder is not None:
        if dim != 3:
            raise ConfigError(f"{where}.cylinder: cylinders are 3D (scene.dimension = {dim}); a disc is a sphere in 2D")
        if len(owner.cylinder.centre) != 3:
            raise ConfigError(f"{where}.cylinder.centre: needs 3 coordinates")
    if owner.surface is not None and dim != 3:
        raise ConfigError(f"{where}.surface: meshes bound 3D solids (scene.dimension = {dim})")
    if owner.polygon is not None:
        _check_polygon(owner.polygon, f"{where}.polygon", dim)
    for key, load in (("surface", geometry.load_surface), ("points", geometry.load_points)):
        if getattr(owner, key) is None:
            continue
        path = os.path.abspath(base / getattr(owner, key))
        setattr(owner, key, path)
        try:
            loaded = load(path)
        except geometry.GeometryFileError as exc:
            raise ConfigError(f"{where}.{key}: {exc}") from None
        if key == "points" and loaded.shape[1] != dim:
            raise ConfigError(f"{where}.points: {path}: its points have {loaded.shape[1]} coordinates "
                              f"(scene.dimension = {dim})")


def _check_polygon(vertices: list[list[float]], where: str, dim: int) -> None:
    """At least three vertices of two coordinates, enclosing an area."""
    if dim != 2:
        raise ConfigError(f"{where}: polygons bound 2D solids (scene.dimension = {dim}); use a surface mesh in 3D")
    if len(vertices) < 3 or any(len(v) != 2 for v in vertices):
        raise ConfigError(f"{where}: needs at least three vertices of 2 coordinates")
    a = np.asarray(vertices, dtype=float)
    b = np.roll(a, -1, axis=0)
    if abs(np.sum(a[:, 0] * b[:, 1] - b[:, 0] * a[:, 1])) == 0.0:
        raise ConfigError(f"{where}: the vertices enclose no area")


def _check_open_caps(tank: Tank, where: str) -> None:
    """Only a cylinder's end caps can be left open (the sides along its axis)."""
    if tank.open is None:
        return
    if tank.cylinder is None:
        raise ConfigError(f"{where}.open: applies to box walls (inner), obstacles and cylinders, not to a {tank.kind()}")
    caps = geometry.side_names(3)["xyz".index(tank.cylinder.axis)]
    bad = [s for s in tank.open if s not in caps]
    if bad:
        raise ConfigError(f"{where}.open: {bad} are not end caps of a cylinder along {tank.cylinder.axis} "
                          f"(its caps: {', '.join(caps)})")


def _check_output_count(output: OutputSettings, t_end: float, source: str) -> None:
    """Refuse output cadences that would write more snapshots or probe samples than their limits."""
    cadences = [("every", output.every, "max_snapshots", output.max_snapshots, "snapshots")]
    if output.probes:
        cadences.append(("probe_every", output.probe_every or output.every, "max_probe_samples",
                         output.max_probe_samples, "probe samples"))
    for key, every, limit_key, limit, what in cadences:
        ratio = t_end / every  # t = 0 and every multiple of every up to t_end: floor(ratio) + 1
        if ratio + 1 > limit:
            count = f"{math.floor(ratio + 1e-6) + 1:,}" if ratio < 1e18 else f"{ratio:.3g}"
            raise ConfigError(f"{source}: output.{key}: {every:g} s up to run.t_end = {t_end:g} s would take {count} "
                              f"{what}, more than output.{limit_key} = {limit:,}; choose a longer output.{key} or "
                              f"raise output.{limit_key}")


def _check_probes(output: OutputSettings, dim: int, source: str) -> None:
    for name, probe in output.probes.items():
        where = f"{source}: output.probes.{name}"
        if (probe.point is None) == (probe.line is None):
            raise ConfigError(f"{where}: give exactly one of point and line")
        _check_gauge(probe, where, dim)
        ends = {"point": probe.point} if probe.point is not None else {"line.start": probe.line.start, "line.end": probe.line.end}  # type: ignore[union-attr]
        for key, position in ends.items():
            if len(position) != dim:
                raise ConfigError(f"{where}.{key}: needs {dim} coordinates (scene.dimension = {dim})")


def _check_gauge(probe: Probe, where: str, dim: int) -> None:
    """What each measure needs: an elevation gauge a line, a volume gauge a point and a normal;
    neither samples fields."""
    if probe.measure != "fields" and (probe.fields != ["p"] or probe.include_walls is not None):  # not the defaults
        raise ConfigError(f"{where}: fields and include_walls apply to measure: fields")
    if probe.measure == "elevation" and probe.line is None:
        raise ConfigError(f"{where}.line: an elevation gauge is a line from the water column up through the surface")
    if probe.measure == "volume":
        if probe.point is None or probe.normal is None:
            raise ConfigError(f"{where}: a volume gauge needs a point and the normal of its plane")
        if len(probe.normal) != dim or not np.any(np.asarray(probe.normal, dtype=float) != 0.0):
            raise ConfigError(f"{where}.normal: needs {dim} components, not all zero")
    elif probe.normal is not None:
        raise ConfigError(f"{where}.normal: applies to measure: volume")


def _check_polyline(tank: Tank, where: str, dim: int) -> None:
    if dim != 2:
        raise ConfigError(f"{where}.polyline: polylines are 2D walls (scene.dimension = {dim}); use inner boxes")
    vertices = tank.polyline or []
    if len(vertices) < 2 or any(len(v) != 2 for v in vertices):
        raise ConfigError(f"{where}.polyline: needs at least two vertices of 2 coordinates")
    if np.any(np.sqrt((np.diff(np.asarray(vertices, dtype=float), axis=0) ** 2).sum(axis=1)) <= 0.0):
        raise ConfigError(f"{where}.polyline: two consecutive vertices coincide")
    if tank.open is not None:
        raise ConfigError(f"{where}.open: applies to box walls (inner), not to a polyline")


def _check_plane(tank: Tank, where: str, dim: int) -> None:
    if dim != 3:
        raise ConfigError(f"{where}.plane: planes are 3D walls (scene.dimension = {dim}); use a polyline or inner boxes")
    plane = tank.plane
    assert plane is not None
    if len(plane.corner) != 3 or len(plane.edges) != 2 or any(len(e) != 3 for e in plane.edges):
        raise ConfigError(f"{where}.plane: needs a corner of 3 coordinates and two edges of 3 components")
    u, v = np.asarray(plane.edges, dtype=float)
    lengths = np.sqrt(u @ u), np.sqrt(v @ v)
    if min(lengths) <= 0.0:
        raise ConfigError(f"{where}.plane.edges: an edge has zero length")
    if abs(u @ v) > 1e-9 * lengths[0] * lengths[1]:
        raise ConfigError(f"{where}.plane.edges: u and v must be perpendicular (u . v = {u @ v:g})")
    for name in ("open", "side"):
        if getattr(tank, name) is not None:
            raise ConfigError(f"{where}.{name}: does not apply to a plane")


def _check_wall_velocity(tank: Tank, where: str, dim: int) -> None:
    """A wall's velocity: a vector of the scene's dimension, and not together with a motion."""
    if tank.velocity is not None and len(tank.velocity) != dim:
        raise ConfigError(f"{where}.velocity: needs {dim} components (scene.dimension = {dim})")
    if tank.velocity is not None and tank.motion is not None:
        raise ConfigError(f"{where}: give either velocity (a wall that keeps its place) or motion (a wall that moves)")


def _wall_motions(registry: Registry, scene: Scene, source: str,
                  allow_import: bool) -> tuple[dict[int, WallMotionPlugin], list[Any]]:
    """The motion plugin of each moving wall entry, prepared for the scene, and every entry's
    resolved ``motion`` section (None for a fixed wall)."""
    gravity = np.asarray(scene.gravity if scene.gravity is not None else [0.0] * scene.dimension, dtype=float)
    motions: dict[int, WallMotionPlugin] = {}
    sections: list[Any] = []
    for k, tank in enumerate(scene.walls):
        if tank.motion is None:
            sections.append(None)
            continue
        key = ("scene", "walls", k, "motion")
        plugin, section = plugin_from_section(registry, "wall_motion", tank.motion, source, key,
                                              allow_import=allow_import)
        assert isinstance(plugin, WallMotionPlugin)
        try:
            plugin.prepare(scene.dimension, gravity)
        except ConfigError as exc:
            raise ConfigError(f"{source}: {'.'.join(map(str, key))}.{exc}") from None
        motions[k] = plugin
        sections.append(section)
    return motions, sections


def _absorbers(registry: Registry, scene: Scene, source: str, allow_import: bool) -> tuple[list[AbsorptionPlugin], list[Any]]:
    """The scene's absorption plugins, prepared for its dimension, and their resolved sections."""
    absorbers: list[AbsorptionPlugin] = []
    sections: list[Any] = []
    for k, entry in enumerate(scene.absorption):
        key = ("scene", "absorption", k)
        plugin, section = plugin_from_section(registry, "absorption", entry, source, key, allow_import=allow_import)
        assert isinstance(plugin, AbsorptionPlugin)
        try:
            plugin.prepare(scene.dimension)
        except ConfigError as exc:
            raise ConfigError(f"{source}: {'.'.join(map(str, key))}.{exc}") from None
        absorbers.append(plugin)
        sections.append(section)
    return absorbers, sections


def _resolve_plugin(registry: Registry, family: str, section: Any, source: str,
                    allow_import: bool = False) -> tuple[Plugin, dict[str, Any]]:
    return plugin_from_section(registry, family, section, source, ("physics", family), DEFAULT_PLUGINS[family],
                               allow_import)


def plugin_from_section(registry: Registry, family: str, section: Any, source: str, key: tuple[str | int, ...],
                        default: str | None = None, allow_import: bool = False) -> tuple[Plugin, dict[str, Any]]:
    """A plugin from its config section (a name, or a mapping of ``name`` and parameters), with
    key-path errors; ``default`` names the plugin of an omitted section or name."""
    path = ".".join(str(k) for k in key)
    if section is None and default is not None:
        section = {"name": default}
    elif isinstance(section, str):
        section = {"name": section}
    elif not isinstance(section, dict):
        raise ConfigError(f"{source}: {path}: expected a plugin name or a mapping with 'name'")
    section = dict(section)
    name = section.pop("name", default)
    if name is None:
        raise ConfigError(f"{source}: {path}.name: required")
    info = registry.get(family, str(name), key_path=f"{source}: {path}.name", allow_import=allow_import)
    try:
        params = info.cls.Parameters.model_validate(section)
    except ValidationError as exc:
        raise ConfigError(format_validation_error(exc, info.cls.Parameters, key, source)) from None
    return info.cls(params), {"name": info.name, **params.model_dump(mode="json")}


def _material_eos(registry: Registry, scene: Scene, own: Plugin, own_section: Any, source: str,
                  allow_import: bool) -> Plugin:
    """The scene's equations of state, one per material: the scene's own fluid (index 0) first,
    then ``scene.materials`` in their order, each omitted ``eos`` a copy of physics.eos."""
    assert isinstance(own, EOSPlugin)
    members: list[tuple[EOSPlugin, float]] = [(own, scene.rho0)]
    for name, material in scene.materials.items():
        section = material.eos if material.eos is not None else own_section
        plugin, _ = plugin_from_section(registry, "eos", section, source, ("scene", "materials", name, "eos"),
                                        DEFAULT_PLUGINS["eos"], allow_import)
        assert isinstance(plugin, EOSPlugin)
        members.append((plugin, material.rho0))
    try:
        return MaterialEOS(members, list(scene.materials))
    except ConfigError as exc:
        raise ConfigError(f"{source}: {exc}") from None


def _material_energy(registry: Registry, scene: Scene, own: Plugin, own_section: Any, source: str,
                     allow_import: bool) -> Plugin:
    """The scene's energy equations, one per material as for the EOS, each omitted ``energy``
    physics.energy; ``own`` alone when every material has the same (one term each, no branch)."""
    assert isinstance(own, EnergyPlugin)
    members = [own]
    for name, material in scene.materials.items():
        section = material.energy if material.energy is not None else own_section
        plugin, _ = plugin_from_section(registry, "energy", section, source, ("scene", "materials", name, "energy"),
                                        DEFAULT_PLUGINS["energy"], allow_import)
        assert isinstance(plugin, EnergyPlugin)
        members.append(plugin)
    if all(type(m) is type(own) and m.params == own.params for m in members):
        return own
    return MaterialEnergy(members, list(scene.materials))


def resolve(data: dict[str, Any], source: str = "<config>", allow_import: bool = False) -> ResolvedConfig:
    """Validate a raw config mapping and fill in every default; ``allow_import`` lets plugin names
    be import paths (``module:Class``), which are otherwise refused unimported."""
    try:
        top = TopLevel.model_validate(data)
    except ValidationError as exc:
        raise ConfigError(format_validation_error(exc, TopLevel, (), source)) from None
    _check_scene_shapes(top.scene, source)
    _check_probes(top.output, top.scene.dimension, source)
    _check_output_count(top.output, top.run.t_end, source)
    unknown = [f for f in top.physics if f not in FAMILIES]
    if unknown:
        close = difflib.get_close_matches(unknown[0], list(FAMILIES), n=1, cutoff=0.5)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise ConfigError(f"{source}: physics.{unknown[0]}: unknown plugin family{hint} (families: {', '.join(FAMILIES)})")
    registry = get_registry()
    plugins: dict[str, Plugin] = {}
    physics: dict[str, Any] = {}
    for family in FAMILIES:
        plugins[family], physics[family] = _resolve_plugin(registry, family, top.physics.get(family), source,
                                                           allow_import)
    if top.scene.materials:
        plugins["eos"] = _material_eos(registry, top.scene, plugins["eos"], top.physics.get("eos"), source, allow_import)
        plugins["energy"] = _material_energy(registry, top.scene, plugins["energy"], top.physics.get("energy"),
                                             source, allow_import)
    for family, plugin in plugins.items():
        if top.scene.dimension not in plugin.dimensions:
            raise ConfigError(f"{source}: physics.{family}: {physics[family]['name']} works in "
                              f"{' and '.join(map(str, plugin.dimensions))} dimensions, not in the scene's "
                              f"{top.scene.dimension} (scene.dimension)")
    for plugin in plugins.values():
        try:
            plugin.check_plugins(plugins)
        except ConfigError as exc:
            raise ConfigError(f"{source}: {exc}") from None
    wall_motions, motion_sections = _wall_motions(registry, top.scene, source, allow_import)
    scene_data = top.scene.model_dump(mode="json")
    for wall, section in zip(scene_data["walls"], motion_sections, strict=True):
        wall["motion"] = section
    absorbers, scene_data["absorption"] = _absorbers(registry, top.scene, source, allow_import)
    resolved = {
        "scene": scene_data,
        "physics": physics,
        "run": top.run.model_dump(mode="json"),
        "output": top.output.model_dump(mode="json"),
    }
    cfg = ResolvedConfig(resolved, top.scene, top.run, top.output, plugins, source, wall_motions, absorbers)
    from .simulation import check_scene  # the scene builder depends on this module

    check_scene(cfg)
    return cfg


def load_config(path: str | Path, overrides: list[str] | None = None, allow_import: bool = False) -> ResolvedConfig:
    """Read, override and validate a config file (the Python face of ``sphfw validate``). An error
    at a key an override set names the override, not the file."""
    overrides = list(overrides or [])
    data = apply_overrides(read_yaml(path), overrides)
    try:
        cfg = resolve(data, source=str(path), allow_import=allow_import)
    except ConfigError as exc:
        raise ConfigError(_blame_overrides(str(exc), str(path), overrides)) from None
    cfg.overrides = overrides
    return cfg


def _blame_overrides(message: str, source: str, overrides: list[str]) -> str:
    """Each line of ``message`` that starts at a key (or inside a key) an override set starts at the override."""
    keys = {item.partition("=")[0].strip(): item for item in overrides}
    lines = []
    for line in message.split("\n"):
        for key, item in keys.items():
            if line.startswith((f"{source}: {key}:", f"{source}: {key}.")):
                line = f"--set {item!r}: " + line[len(source) + 2:]
                break
        lines.append(line)
    return "\n".join(lines)


def json_schema() -> dict[str, Any]:
    """JSON Schema of a whole config, built from the installed plugins' parameter models."""
    schema = TopLevel.model_json_schema()
    registry = get_registry()
    families: dict[str, Any] = {}
    for family, description in FAMILIES.items():
        choices = []
        for name in registry.names(family):
            sub = registry.plugins[family][name].cls.Parameters.model_json_schema()
            sub.setdefault("properties", {})["name"] = {"const": name}
            sub["required"] = ["name", *sub.get("required", [])]
            sub["title"] = name
            choices.append(sub)
        families[family] = {
            "description": f"{description}; default {DEFAULT_PLUGINS[family]!r}",
            "anyOf": [{"type": "string", "enum": registry.names(family)}, *choices],
        }
    schema["properties"]["physics"] = {
        "type": "object",
        "additionalProperties": False,
        "properties": families,
        "description": "one plugin per family",
    }
    return schema
