"""The ``run`` and ``output`` sections of a config: run length and cadence, the health checks,
snapshots and probes, with the checks that need only these sections and the scene's dimension."""
from __future__ import annotations

import math
import re
from pathlib import PurePath
from typing import Any, Literal

import numpy as np
from pydantic import Field, field_validator

from .errors import ConfigError
from .models import StrictModel


class Strict(StrictModel):
    pass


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


def check_output_count(output: OutputSettings, t_end: float, source: str) -> None:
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


def check_probes(output: OutputSettings, dim: int, source: str) -> None:
    for name, probe in output.probes.items():
        where = f"{source}: output.probes.{name}"
        if (probe.point is None) == (probe.line is None):
            raise ConfigError(f"{where}: give exactly one of point and line")
        check_gauge(probe, where, dim)
        ends = {"point": probe.point} if probe.point is not None else {"line.start": probe.line.start, "line.end": probe.line.end}  # type: ignore[union-attr]
        for key, position in ends.items():
            if len(position) != dim:
                raise ConfigError(f"{where}.{key}: needs {dim} coordinates (scene.dimension = {dim})")


def check_gauge(probe: Probe, where: str, dim: int) -> None:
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
