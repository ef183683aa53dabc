"""The hydrostatic state of a scene at rest under gravity: the density the standard initial
conditions start from where ``scene.hydrostatic_start`` asks for it (their ``start_density``,
from ``HydrostaticStart``, which a third-party initial condition may subclass as well)."""
from __future__ import annotations

import numpy as np

from sphfw.sdk import EOSPlugin, InitialConditionPlugin, SceneContext


def fluid_surface(bounds: list[tuple[np.ndarray, np.ndarray]], up: np.ndarray, x: np.ndarray, reach: float) -> np.ndarray:
    """Height of the free surface above each point: the highest top of the fluid blocks over it,
    or, for a point beside every block within ``reach`` of one (a side wall), of the nearest
    blocks; -inf (dry) for a point farther than that from every block (the floor and far wall of
    a dam break, which no fluid reaches at t = 0). With gravity along no axis, the highest top of
    all blocks."""
    tops = np.array([max(lower @ up, upper @ up) for lower, upper in bounds])
    vertical = np.flatnonzero(np.isclose(np.abs(up), 1.0))
    if len(vertical) != 1:
        return np.full(len(x), tops.max())
    across = [axis for axis in range(x.shape[1]) if axis != vertical[0]]
    gap = np.zeros((len(bounds), len(x)))  # horizontal distance from each point to each block
    for k, (lower, upper) in enumerate(bounds):
        lower, upper = lower[across], upper[across]
        outside = np.maximum(lower - x[:, across], 0.0) + np.maximum(x[:, across] - upper, 0.0)
        gap[k] = np.sqrt((outside**2).sum(axis=1))
    closest = gap.min(axis=0)
    nearest = (gap <= closest + 1e-12) & (closest <= reach)
    return np.where(nearest, tops[:, None], -np.inf).max(axis=0)


def hydrostatic_density(ctx: SceneContext, eos: EOSPlugin, x: np.ndarray, material: np.ndarray) -> np.ndarray:
    """Density at rest under gravity: the EOS inverted at p = rho0 |g| depth below the surface of
    the water over each particle (zero above it): a reservoir next to a shallower basin starts
    with each at its own depth, and a wall particle farther than the kernel support from every
    fluid block at ambient pressure (it has no fluid neighbour to hold it up). Blocks of another
    material add (rho_k - rho0) |g| times the part of their height above the particle, for the
    particles below them: the weight of the layers above, heavy or light. Each particle's
    density is then its own material's EOS inverted. The blocks are the scene context's
    ``block_bounds``; "near" a block is within the kernel's support radius."""
    g = np.asarray(ctx.gravity)
    up = -g / np.linalg.norm(g)
    bounds = [(np.asarray(lower), np.asarray(upper)) for lower, upper in ctx.block_bounds]
    depth = np.maximum(fluid_surface(bounds, up, x, ctx.kernel_support * ctx.h) - x @ up, 0.0)
    weight = ctx.rho0 * depth
    for (lower, upper), k in zip(bounds, ctx.block_materials):
        if k > 0:
            weight += (ctx.material_densities[k] - ctx.rho0) * layer_above(lower, upper, up, x)
    pressure = np.linalg.norm(g) * weight
    rho = np.empty(len(x))
    for k, member in enumerate(eos.members):
        chosen = material == k
        rho[chosen] = member.density_for_pressure(pressure[chosen], eos.member_context(k, ctx))
    return rho


def layer_above(lower: np.ndarray, upper: np.ndarray, up: np.ndarray, x: np.ndarray) -> np.ndarray:
    """How much of the box [lower, upper]'s height lies above each point, for the points under it
    (0 beside it)."""
    vertical = int(np.argmax(np.abs(up)))
    across = [axis for axis in range(x.shape[1]) if axis != vertical]
    under = np.all((x[:, across] >= lower[across]) & (x[:, across] <= upper[across]), axis=1)
    sign = np.sign(up[vertical])  # heights along the axis closest to "up"
    bottom, top = sorted((lower[vertical] * sign, upper[vertical] * sign))
    above = np.clip(top - np.maximum(x[:, vertical] * sign, bottom), 0.0, None)
    return np.where(under, above, 0.0)


class HydrostaticStart(InitialConditionPlugin):
    """An initial condition that starts every particle from ``hydrostatic_density``; its
    ``apply`` then sets the condition's own velocity (and pressure) on top."""

    def start_density(self, x: np.ndarray, material: np.ndarray, ctx: SceneContext, eos: EOSPlugin) -> np.ndarray:
        return hydrostatic_density(ctx, eos, x, material)
