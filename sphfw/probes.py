"""Probes: particle fields sampled during a run at fixed points, written to ``diagnostics.nc``.

Each value is the particle approximation of the review (eq 6) normalised by the kernel sum
(Shepard 1968; the normalisation of the review's eq 15 applied to any field)

    f(x_p) = sum_j f_j V_j W(x_p - x_j, h_j) / sum_j V_j W(x_p - x_j, h_j),   V_j = m_j / rho_j,

over the neighbours j of the point within the kernel support, with the scene's kernel and its
minimum image along periodic axes. The normalisation makes it exact for a constant field and
keeps a point next to a wall or the free surface from being pulled towards zero by the missing
neighbours. Wall particles enter the sums where the boundary plugin's walls take part in the
kernel sums (their values are then the wall treatment's: the dynamic particles' own pressure,
Adami's extrapolated one), not for force-only walls, whose particles carry no fluid state; a
probe's ``include_walls`` overrides that. A point without a neighbour samples NaN.

Two gauges measure the free surface instead of sampling fields:

* ``measure: elevation``, a wave gauge: the fluid's kernel sum phi(x) = sum_j V_j W(x - x_j, h_j)
  (fluid particles only) is about 1 inside the fluid and 1/2 on its surface, where the kernel is
  cut in half. Walking up the gauge's line, the elevation is the first height where phi, having
  reached 1/2, falls below it again (between two points, linearly). Drops and spray above the
  water column lie beyond a gap where phi < 1/2 and do not count; a dry gauge (phi below 1/2 all
  along, e.g. above a beach between waves) reads NaN. (The criterion of DualSPHysics' gauges, Crespo et al. 2015, Comput. Phys. Commun. 187,
  section 4, with the fluid fraction for their mass threshold.)
* ``measure: volume``: the volume sum m_j / rho_j of the fluid particles on the normal's side of
  a plane through the point, e.g. the water collected behind a sea wall; its increase between
  two samples is the overtopped volume (per metre of crest in 2D, where the volume is an area).
"""
from __future__ import annotations

import logging
from dataclasses import dataclass
from typing import Any

import numpy as np
import xarray as xr

from .errors import ConfigError
from .particles import BOUNDARY, FLUID, OUTSIDE
from .plugin import BoundaryPlugin
from .settings import OutputSettings, Probe

log = logging.getLogger("sphfw")

PREFIX = "probe_"


def probe_points(probe: Probe) -> np.ndarray:
    """The (P, D) points of a probe: one, or a line's evenly spaced ones."""
    if probe.point is not None:
        return np.asarray([probe.point], dtype=float)
    assert probe.line is not None
    start, end = np.asarray(probe.line.start, dtype=float), np.asarray(probe.line.end, dtype=float)
    return start + np.linspace(0.0, 1.0, probe.line.points)[:, None] * (end - start)


@dataclass
class Probes:
    """The probes of a config, ready to sample the particles of a simulation."""

    probes: dict[str, Probe]
    points: dict[str, np.ndarray]
    include_walls: dict[str, bool]

    @classmethod
    def of(cls, output: OutputSettings, boundary: BoundaryPlugin, fields: dict[str, np.ndarray], source: str) -> Probes:
        """The probes of ``output``, for a scheme with these fields and walls; a field the scheme
        does not have is a config error."""
        for name, probe in output.probes.items():
            unknown = [f for f in probe.fields if f not in fields or fields[f].shape[0] != len(fields["x"])]
            if unknown:
                available = sorted(k for k, v in fields.items() if v.shape[0] == len(fields["x"]) and v.ndim <= 2)
                raise ConfigError(f"{source}: output.probes.{name}.fields: {unknown} are not fields of this "
                                  f"scheme; available: {', '.join(available)}")
        return cls(dict(output.probes), {name: probe_points(p) for name, p in output.probes.items()},
                   {name: p.measure == "fields" and (boundary.walls_in_sums if p.include_walls is None else p.include_walls)
                    for name, p in output.probes.items()})

    def warn_near_walls(self, sim: Any) -> None:
        """Warn of probe points closer to a wall particle than the kernel support: their values
        are partly the wall treatment's (or, walls left out, from a truncated neighbourhood)."""
        f = sim.state.fields
        radius = sim.evaluate.support_radius(f["h"])
        for name, points in self.points.items():
            if self.probes[name].measure != "fields":  # a gauge reaches below the bed by design
                continue
            start, _ = self._neighbours(sim, points, f["kind"] == BOUNDARY)
            near = np.flatnonzero(np.diff(start) > 0)
            if near.size:
                log.warning("output.probes.%s: %d of its %d points lie closer than the kernel support (%.4g m) to a "
                            "wall (first at %s); values there depend on the wall treatment", name, near.size,
                            len(points), radius, np.round(points[near[0]], 4).tolist())

    def _neighbours(self, sim: Any, points: np.ndarray, active: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        f = sim.state.fields
        ev = sim.evaluate
        return ev.search.near_points(points, np.ones(len(points), dtype=bool), f["x"], ev.support_radius(f["h"]),
                                ev.lower, ev.period, active)

    def sample(self, sim: Any) -> dict[str, Any]:
        """One sample of every probe: ``probe_<name>_<field>`` (or ``_elevation``, ``_volume``)
        -> value(s), as plain lists."""
        row: dict[str, Any] = {"time": sim.state.time}
        for name, probe in self.probes.items():
            if probe.measure == "volume":
                row[f"{PREFIX}{name}_volume"] = [self._volume_beyond(sim, probe)]
                continue
            index, owner, weights, total = self._kernel_sums(sim, name)
            if probe.measure == "elevation":
                row[f"{PREFIX}{name}_elevation"] = [surface_height(self.points[name], total)]
                continue
            f = sim.state.fields
            points = self.points[name]
            for field in probe.fields:
                values = f[field][index].reshape(len(index), int(np.prod(f[field].shape[1:])))
                sums = np.stack([np.bincount(owner, weights * values[:, c], minlength=len(points))
                                 for c in range(values.shape[1])], axis=1)
                with np.errstate(invalid="ignore", divide="ignore"):
                    shepard = np.where(total[:, None] > 0, sums / total[:, None], np.nan)
                row[f"{PREFIX}{name}_{field}"] = shepard.reshape(len(points), *f[field].shape[1:]).tolist()
        return row

    def _kernel_sums(self, sim: Any, name: str) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(neighbours, the point each belongs to, their weights V_j W, each point's sum of them)."""
        f = sim.state.fields
        points = self.points[name]
        active = f["kind"] != OUTSIDE if self.include_walls[name] else f["kind"] == FLUID
        start, index = self._neighbours(sim, points, active)
        weights = np.empty(len(index))
        sim.evaluate.scheme.module.point_weights(points, start, index, f["x"], f["h"], f["m"], f["rho"],
                                                 sim.evaluate.period, sim.evaluate.kernel_sigma, weights)
        owner = np.repeat(np.arange(len(points)), np.diff(start))
        return index, owner, weights, np.bincount(owner, weights, minlength=len(points))

    @staticmethod
    def _volume_beyond(sim: Any, probe: Probe) -> float:
        f = sim.state.fields
        fluid = f["kind"] == FLUID
        side = (f["x"][fluid] - np.asarray(probe.point)) @ np.asarray(probe.normal, dtype=float) > 0.0
        return float((f["m"][fluid][side] / f["rho"][fluid][side]).sum())

    def dataset(self, rows: list[dict[str, Any]]) -> xr.Dataset:
        """The samples as variables over ``probe_time`` (and ``probe_<name>_point`` for a line,
        ``component`` for a vector field), with each probe's positions as a coordinate."""
        data_vars: dict[str, Any] = {}
        coords: dict[str, Any] = {"probe_time": [row["time"] for row in rows]}
        for name, probe in self.probes.items():
            along = f"{PREFIX}{name}_point"
            line = probe.line is not None and probe.measure == "fields"
            coords[f"{PREFIX}{name}_position"] = ((along, "component") if line else ("component",),
                                                  self.points[name] if line else self.points[name][0])
            for field in probe.fields if probe.measure == "fields" else [probe.measure]:
                key = f"{PREFIX}{name}_{field}"
                values = np.array([row[key] for row in rows])
                if not line or probe.measure != "fields":
                    values = values[:, 0]
                dims = ("probe_time", *((along,) if line else ()), *(("component",) if values.ndim > 1 + line else ()))
                data_vars[key] = (dims, values)
        return xr.Dataset(data_vars, coords=coords)



def surface_height(points: np.ndarray, fraction: np.ndarray) -> float:
    """The last coordinate where the fluid fraction along the gauge's points, having reached 1/2,
    first falls below it again, interpolated between the two points around the crossing: the
    end's if the water stands above the gauge, NaN if the fraction never reaches 1/2 (dry)."""
    wet = np.flatnonzero(fraction >= 0.5)
    if wet.size == 0:
        return float("nan")
    below = np.flatnonzero(fraction[wet[0]:] < 0.5)
    if below.size == 0:
        return float(points[-1, -1])
    k = wet[0] + int(below[0])
    share = (fraction[k - 1] - 0.5) / (fraction[k - 1] - fraction[k])
    return float(points[k - 1, -1] + share * (points[k, -1] - points[k - 1, -1]))
