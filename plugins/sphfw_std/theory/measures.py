"""Measurements on snapshots that validation tests and reports share: a tank's pressure profile, a
free surface's front, a drop's wetted width, a gravity current's fronts, and the theory they are
compared with."""
from __future__ import annotations

import numpy as np
from scipy.optimize import brentq

STANDARD_GRAVITY = 9.81


def hydrostatic_bands(z: np.ndarray, p: np.ndarray, depth: float, rho0: float, g: float, dx: float
                      ) -> list[tuple[float, int, float, float]]:
    """The pressure of fluid at rest, layer by layer: per band of 2 dx from z = 0 up to H - 2 dx
    (below the top layer of particles, whose pressure the free surface sets), (band centre,
    particles in it, their mean p, their mean rho0 g (H - z)). ``z``: the fluid particles' heights
    above the floor, ``p`` their pressures; empty bands are left out."""
    width = 2.0 * dx
    rows = []
    for k in range(round((depth - width) / width)):
        lo = k * width
        sel = (z >= lo) & (z < lo + width)
        if sel.any():
            rows.append((lo + dx, int(sel.sum()), float(p[sel].mean()), float((rho0 * g * (depth - z[sel])).mean())))
    return rows


def surface_front(x: np.ndarray, dx: float, level: float, length: float) -> float:
    """The downstream end of the fluid higher than ``level``: the right edge of the last column
    (2 dx wide, from x = 0 to ``length``) whose highest particle's top, y + dx/2, exceeds it.
    ``x`` holds the fluid particles' positions (N, 2)."""
    edges = np.arange(0.0, length + 2.0 * dx, 2.0 * dx)
    column = np.digitize(x[:, 0], edges)
    surface = np.zeros(len(edges) + 1)
    np.maximum.at(surface, column, x[:, 1] + 0.5 * dx)
    high = np.flatnonzero(surface > level)
    return float(edges[high.max() - 1] + dx) if len(high) else 0.0


def wetted_half_width(x: np.ndarray, dx: float, floor: float = 0.0) -> float:
    """Half the width of the fluid touching a floor: of the particles within 1.5 dx of it, half
    their x range plus half a spacing (each particle owns dx). ``x``: fluid positions (N, 2)."""
    wet = x[x[:, 1] < floor + 1.5 * dx]
    return float(0.5 * (wet[:, 0].max() - wet[:, 0].min()) + 0.5 * dx) if len(wet) else 0.0


def stoker_bore(h0: float, h1: float, g: float = STANDARD_GRAVITY) -> tuple[float, float]:
    """(depth h_m behind the bore, bore speed S) of a dam break of depth h0 onto still water of
    depth h1 < h0 (Stoker 1957, Water Waves, section 10.8): the rarefaction keeps
    u + 2 sqrt(g h) = 2 sqrt(g h0); across the bore S (h_m - h1) = u_m h_m (mass) and
    S^2 = g h_m (h_m + h1) / (2 h1) (momentum)."""
    def speed(hm: float) -> float:
        return float(np.sqrt(g * hm * (hm + h1) / (2.0 * h1)))

    def residual(hm: float) -> float:
        return speed(hm) * (1.0 - h1 / hm) + 2.0 * np.sqrt(g * hm) - 2.0 * np.sqrt(g * h0)

    hm = float(brentq(residual, h1 * (1.0 + 1e-12), h0))
    return hm, speed(hm)


def noh_planar_density(x: np.ndarray, t: float, gamma: float, rho0: float = 1.0) -> np.ndarray:
    """Density of Noh's problem in planar geometry (Noh 1987, section 4.1): cold gas of density
    rho0 streaming at unit speed onto x = 0 is stopped by a shock at |x| = (gamma - 1) t / 2,
    behind which rho = rho0 (gamma + 1)/(gamma - 1); ahead of it the planar flow keeps rho0."""
    shocked = np.abs(x) < 0.5 * (gamma - 1.0) * t
    return np.where(shocked, rho0 * (gamma + 1.0) / (gamma - 1.0), rho0)


def noh_density_error(x: np.ndarray, rho: np.ndarray, t: float, gamma: float) -> float:
    """Mean |rho - rho_exact| of Noh's planar problem over 0.05 < |x| < 0.5: away from the
    wall-heating dip at x = 0 that artificial viscosity leaves (Noh 1987) and the free ends."""
    band = (np.abs(x) > 0.05) & (np.abs(x) < 0.5)
    return float(np.abs(rho[band] - noh_planar_density(x[band], t, gamma)).mean())


def lock_exchange_fronts(x: np.ndarray, material: np.ndarray, lock: float, depth: float,
                         heavy: int = 1) -> tuple[float, float]:
    """How far the two fronts of a lock exchange have run from the lock: the heavy one (material
    ``heavy``, started left of ``lock``, in the lower half of the depth) and the light one (the
    rest, upper half). Each is the third particle from the front, so that one stray particle does
    not set it. ``x``, ``material``: the fluid particles' positions (N, 2) and materials."""
    ahead = np.sort(x[(material == heavy) & (x[:, 1] < 0.5 * depth), 0])
    behind = np.sort(x[(material != heavy) & (x[:, 1] > 0.5 * depth), 0])
    return float(ahead[-3] - lock), float(lock - behind[2])


def benjamin_front_speed(reduced_gravity: float, depth: float) -> float:
    """The front speed of a full-depth lock exchange, U = 0.5 sqrt(g' H) (Benjamin 1968, the
    energy-conserving current filling half the depth; confirmed by Shin, Dalziel & Linden 2004)."""
    return 0.5 * float(np.sqrt(reduced_gravity * depth))
