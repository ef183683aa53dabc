"""What a run records of its state: the conserved and monitored quantities of the fluid
(diagnostics.nc), its energy (the one definition the health check's growth test also uses) and
the fluid particles found inside or behind a wall."""
from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from numba import njit

from .particles import FLUID, OUTSIDE, State
from .plugin import SceneContext, WallMotionPlugin
from .scene.geometry import Wall


@njit(cache=True)
def fluid_energy(kind, m, v, x, gravity, e):  # type: ignore[no-untyped-def]
    """(kinetic, potential, internal) energy of the fluid: the sums over fluid particles of
    m |v|^2 / 2, -m g . x and m e (``e`` empty: no internal energy). ``gravity`` is the scene
    context's ``potential_gravity``: along a periodic axis a body force has no potential. One
    serial pass, fast beside a step at any size (as the health check's reductions)."""
    kinetic, potential, internal = 0.0, 0.0, 0.0
    for i in range(kind.shape[0]):
        if kind[i] != FLUID:
            continue
        speed2, height = 0.0, 0.0
        for a in range(v.shape[1]):
            speed2 += v[i, a] * v[i, a]
            height -= gravity[a] * x[i, a]
        kinetic += 0.5 * m[i] * speed2
        potential += m[i] * height
        if e.shape[0]:
            internal += m[i] * e[i]
    return kinetic, potential, internal


def energy_of(fields: Mapping[str, np.ndarray], gravity: np.ndarray) -> tuple[float, float, float]:
    """``fluid_energy`` of a state's fields."""
    return fluid_energy(fields["kind"], fields["m"], fields["v"], fields["x"], gravity, fields.get("e", np.zeros(0)))


def leaked_particles(state: State, walls: list[Wall], layers: list[int], dx: float,
                     motions: Mapping[int, WallMotionPlugin]) -> np.ndarray:
    """Mask of the fluid particles inside or behind a wall (beyond a closed side of a wall's inner
    box, or on a polyline's wall side within its rows; moving with the wall): ``walls`` is each
    wall entry's geometry, ``layers`` its rows of spacing ``dx``."""
    f = state.fields
    x = f["x"][f["kind"] == FLUID]
    leaked = np.zeros(len(x), dtype=bool)
    for k, (wall, rows) in enumerate(zip(walls, layers)):
        at_start = motions[k].pose(state.time).to_start(x) if k in motions else x
        leaked |= wall.behind(at_start, rows * dx)
    mask = np.zeros(len(f["x"]), dtype=bool)
    mask[f["kind"] == FLUID] = leaked
    return mask


def diagnostics_row(state: State, ctx: SceneContext, dt: float, limit: str, wall: float,
                    rebuilds: int) -> dict[str, Any]:
    """Conserved and monitored quantities of the fluid at the current time.

    The mechanical energy is kinetic plus gravitational (``fluid_energy``); the elastic energy of
    the weakly compressible fluid is not included. Where the scheme evolves an internal energy
    e, the total energy is kinetic plus internal. Particles that left the domain are not fluid
    any more.
    """
    f = state.fields
    fluid = f["kind"] == FLUID
    m = f["m"][fluid]
    v = f["v"][fluid]
    speed = np.sqrt((v * v).sum(axis=1))
    nn = state.rates["nn"][fluid]
    kinetic, potential, internal = energy_of(f, ctx.potential_gravity)
    energies = {"internal_energy": internal, "total_energy": kinetic + internal} if "e" in f else {}
    return {
        "time": state.time,
        "step": state.step,
        "dt": dt,
        "dt_limit": limit,
        "mass": float(m.sum()),
        "momentum": (m[:, None] * v).sum(axis=0),
        "kinetic_energy": kinetic,
        "potential_energy": potential,
        "mechanical_energy": kinetic + potential,
        **energies,
        "max_speed": float(speed.max(initial=0.0)),
        "max_density": float((f["rho"][fluid]).max(initial=0.0)),
        "min_density": float((f["rho"][fluid]).min(initial=np.inf)),
        "neighbours_mean": float(nn.mean()) if nn.size else 0.0,
        "neighbours_min": int(nn.min(initial=0)),
        "neighbours_max": int(nn.max(initial=0)),
        "min_pair_distance": float(state.rates["rmin"].min(initial=np.inf)),
        "wall_time": wall,
        "neighbour_list_builds": rebuilds,
        "particles_outside": int((f["kind"] == OUTSIDE).sum()),
    }
