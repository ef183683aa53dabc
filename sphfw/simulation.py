"""Build a scene from a resolved config, evaluate the compiled passes, and run the time loop."""
from __future__ import annotations

import functools
import logging
import os
from dataclasses import dataclass, field
from typing import Any

import numba
import numpy as np

from . import geometry
from .assembly import CompiledScheme, PassPlan, load_scheme, scheme_fields
from .config import ResolvedConfig, Scene
from .errors import ConfigError, InstabilityError
from .health import Health
from .neighbours import (
    NeighbourList,
    build_cells,
    build_neighbour_list,
    is_valid,
    point_neighbours,
)
from .particles import BOUNDARY, FLUID, OUTSIDE, State, make_particles
from .plugin import (
    MATERIAL_FIELD,
    MIRROR_FIELD,
    MIRROR_MAP_FIELD,
    OPTIONAL_FIELD_START,
    VECTOR_RATES,
    WALL_ACCELERATION_FIELD,
    WALL_VELOCITY_FIELD,
    BoundaryPlugin,
    EOSPlugin,
    InitialConditionPlugin,
    IntegratorPlugin,
    KernelPlugin,
    NeighbourSearchPlugin,
    SceneContext,
    TimestepPlugin,
    WallMotionPlugin,
)
from .probes import Probes
from .registry import FAMILIES

log = logging.getLogger("sphfw")

WALL_ENTRY = "wall_entry"
"""Core field: the ``scene.walls`` entry a wall particle belongs to (-1 for fluid)."""
SORT_EVERY = 20
"""Steps between re-sorts of the particle arrays by cell (memory locality of the pair loops)."""


def scene_context(cfg: ResolvedConfig) -> SceneContext:
    """Scene numbers plugins derive their run-time parameters from (h, g, H, c0)."""
    scene = cfg.scene
    kernel = cfg.plugins["kernel"]
    assert isinstance(kernel, KernelPlugin)
    dim = scene.dimension
    gravity = tuple(float(g) for g in (scene.gravity or [0.0] * dim))
    g_norm = float(np.linalg.norm(gravity))
    axis = int(np.argmax(np.abs(gravity))) if g_norm > 0 else dim - 1
    height = max(upper[axis] - lower[axis] for lower, upper in (r.bounds() for r in scene.fluid_regions()))
    h = kernel.h_factor * scene.dx
    materials = block_materials(scene)
    densities = (scene.rho0, *(m.rho0 for m in scene.materials.values()))
    ctx = SceneContext(dim, scene.dx, h, scene.rho0, gravity, float(height),
                       period=periodic_lengths(cfg), material_densities=densities,
                       block_states=tuple((b.density or densities[k], b.pressure) for b, k in zip(scene.fluid, materials)),
                       block_materials=materials,
                       kernel_at_dx=kernel.normalisation(dim) / h**dim * kernel.shape(scene.dx / h, dim))
    eos, integrator = cfg.plugins["eos"], cfg.plugins["integrator"]
    assert isinstance(eos, EOSPlugin) and isinstance(integrator, IntegratorPlugin)
    ctx.sound_speed = eos.sound_speed(ctx)
    ctx.courant_number = integrator.default_cfl
    return ctx


def block_materials(scene: Scene) -> tuple[int, ...]:
    """The material index of each fluid block: 0 for the scene's own fluid, then scene.materials in order."""
    index = {name: k + 1 for k, name in enumerate(scene.materials)}
    return tuple(index[b.material] if b.material is not None else 0 for b in scene.fluid)


def periodic_lengths(cfg: ResolvedConfig) -> tuple[float, ...]:
    """Domain length along each periodic axis, 0 along the others."""
    domain = cfg.scene.domain
    dim = cfg.scene.dimension
    if domain is None or not domain.periodic:
        return (0.0,) * dim
    return tuple(float(u - lo) if p else 0.0 for lo, u, p in zip(domain.lower, domain.upper, domain.periodic))


def _expected_particles(cfg: ResolvedConfig) -> float:
    """Lattice sites in the fluid blocks' bounds and the walls' outer boxes, before generating them."""
    scene = cfg.scene

    def sites(lower: np.ndarray, upper: np.ndarray) -> float:
        return float(np.prod((upper - lower) / scene.dx))

    fluid = sum(sites(*r.bounds()) * (scene.dx / (b.dx or scene.dx)) ** scene.dimension
                for r, b in zip(scene.fluid_regions(), scene.fluid))
    walls = sum(t.shape().sites(scene.dx, t.layers) for t in scene.walls)
    return fluid + walls


PARTICLE_LIMIT_VARIABLE = "SPHFW_MAX_PARTICLES"
"""The environment variable (set by ``sphfw run --max-particles``) that bounds scene.max_particles:
a config may lower the guard, never raise it above what its runner allows."""
DEFAULT_PARTICLE_LIMIT = 10_000_000
BYTES_PER_PARTICLE = {1: 900, 2: 900, 3: 1400}
"""Peak memory per particle of a run: 864 MB at 10^6 particles in 2D and 1.4 GB at 10^6 in 3D
(docs/performance.md, measured); 1D, with fewer neighbours, is bounded by the 2D figure."""


def particle_limit() -> int:
    """The largest scene.max_particles a config may set: SPHFW_MAX_PARTICLES, or 10^7."""
    raw = os.environ.get(PARTICLE_LIMIT_VARIABLE, "").strip()
    if not raw:
        return DEFAULT_PARTICLE_LIMIT
    if not raw.isdigit() or int(raw) < 1:
        raise ConfigError(f"{PARTICLE_LIMIT_VARIABLE}={raw!r}: expected a positive whole number of particles")
    return int(raw)


def _available_memory() -> int | None:
    """MemAvailable of /proc/meminfo in bytes, None where there is no such file."""
    try:
        with open("/proc/meminfo", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        return None
    return None


def _check_size(cfg: ResolvedConfig, expected: float) -> None:
    """Refuse, before anything is allocated, a scene of more particles than scene.max_particles or
    the runner's limit allow, or whose estimated memory exceeds what the machine has available."""
    scene = cfg.scene
    outside = particle_limit()
    limit = min(scene.max_particles, outside)
    if expected > limit:
        which = (f"scene.max_particles = {scene.max_particles:,}" if limit == scene.max_particles else
                 f"the limit of {outside:,} ({PARTICLE_LIMIT_VARIABLE} or sphfw run --max-particles; a config's "
                 f"scene.max_particles cannot raise it)")
        raise ConfigError(f"{cfg.source}: scene.dx: {scene.dx} m gives about {expected:.3g} particles, more than {which}")
    need, available = expected * BYTES_PER_PARTICLE[scene.dimension], _available_memory()
    if available is not None and need > available:
        raise ConfigError(f"{cfg.source}: scene.dx: {scene.dx} m gives about {expected:.3g} particles, which need "
                          f"about {need / 2**30:.3g} GiB of memory; this machine has {available / 2**30:.3g} GiB "
                          "available")


def build_particles(cfg: ResolvedConfig, ctx: SceneContext) -> dict[str, np.ndarray]:
    """The particles of a scene in their initial state: fluid blocks first, then walls."""
    scene = cfg.scene
    dim = scene.dimension
    _check_size(cfg, _expected_particles(cfg))
    empty = np.zeros((0, dim))
    solids = [shape for shape in (t.shape() for t in scene.walls) if isinstance(shape, geometry.SolidBody)]
    blocks = [outside_solids(r.fill(b.dx or scene.dx), solids) for r, b in zip(scene.fluid_regions(), scene.fluid)]
    fluid = np.concatenate(blocks or [empty])
    tanks = [wall_points(cfg, k) for k in range(len(scene.walls))]
    walls = np.concatenate(tanks or [empty])
    for k, points in enumerate(blocks):
        if len(points) == 0:
            raise ConfigError(f"{cfg.source}: scene.fluid.{k}: the region holds no particle at dx = "
                              f"{scene.fluid[k].dx or scene.dx}")
    _check_fluid_placement(cfg, fluid)
    _warn_thin_walls(cfg, ctx)
    _check_domain(cfg, ctx, np.concatenate([fluid, walls]))
    fields = make_particles(fluid, walls, geometry.particle_mass(scene.rho0, scene.dx, dim), scene.rho0, ctx.h)
    for name, shape in scheme_fields(cfg.plugins, dim).items():
        if name not in fields:
            fields[name] = np.full((len(fields["x"]), *shape), OPTIONAL_FIELD_START.get(name, 0.0))
    material = np.zeros(len(fields["x"]), dtype=np.int64)  # walls: material 0
    material[:len(fluid)] = np.repeat(ctx.block_materials, [len(points) for points in blocks])
    if MATERIAL_FIELD in fields:
        fields[MATERIAL_FIELD][:] = material
        fields["rho"][:] = np.asarray(ctx.material_densities)[material]
    g = float(np.linalg.norm(ctx.gravity))
    with np.errstate(all="ignore"):  # values the config makes non-finite are reported below, by key
        if scene.hydrostatic_start and g > 0:
            fields["rho"][:] = hydrostatic_density(cfg, ctx, fields["x"], material)
        _set_block_states(cfg, ctx, fields, [len(points) for points in blocks])
    fields[WALL_ENTRY] = np.concatenate([np.full(len(fluid), -1), *(np.full(len(t), k) for k, t in enumerate(tanks))])
    _set_wall_velocities(cfg, fields)
    if MIRROR_FIELD in fields:
        mirrors = [wall_mirror(cfg, k, points) for k, points in enumerate(tanks)]
        fields[MIRROR_FIELD][len(fluid):] = np.concatenate([images for images, _ in mirrors] or [empty])
        fields[MIRROR_MAP_FIELD][len(fluid):] = np.concatenate([maps for _, maps in mirrors] or [np.zeros((0, dim, dim))])
    initial, eos = cfg.plugins["initial_condition"], cfg.plugins["eos"]
    assert isinstance(initial, InitialConditionPlugin) and isinstance(eos, EOSPlugin)
    with np.errstate(all="ignore"):
        initial.apply(fields, fields["kind"] == FLUID, ctx, eos)
        for family in FAMILIES:
            if family in cfg.plugins:
                cfg.plugins[family].start(fields, ctx)
    _check_finite_start(cfg, fields)
    return fields


def _check_finite_start(cfg: ResolvedConfig, fields: dict[str, np.ndarray]) -> None:
    """The initial state must be finite: a value that is not comes from the config (a pressure the
    EOS cannot invert, a velocity or size so large that the initial condition overflows)."""
    for name, values in fields.items():
        if values.dtype.kind == "f" and not np.isfinite(values).all():
            bad = ~np.isfinite(values.reshape(len(values), -1)).all(axis=1)
            raise ConfigError(
                f"{cfg.source}: the initial state has non-finite {name} at {int(bad.sum())} particles (first at "
                f"{np.round(fields['x'][bad][0], 4).tolist()}): check the values that set it (scene.rho0, "
                f"scene.fluid.*.pressure, density and velocity, physics.eos, physics.initial_condition)")


def wall_points(cfg: ResolvedConfig, k: int) -> np.ndarray:
    """The particles of ``scene.walls.<k>`` as the boundary plugin lays them out."""
    tank = cfg.scene.walls[k]
    boundary = cfg.plugins["boundary"]
    assert isinstance(boundary, BoundaryPlugin)
    layout = boundary.wall_layout()
    layers = layout.layers or tank.layers
    spacing = cfg.scene.dx / layout.spacing_ratio
    try:
        return tank.shape().particles(spacing, layers, layout.first_row)
    except ValueError as exc:  # rows on a box's surface need whole spacings
        raise ConfigError(f"{cfg.source}: scene.walls.{k}.{tank.kind()}: {exc} (scene.dx / {layout.spacing_ratio:g}) "
                          f"the boundary plugin lays its particles at") from None


def wall_mirror(cfg: ResolvedConfig, k: int, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The mirror images and maps of the particles of ``scene.walls.<k>``, for a boundary plugin
    that reflects the fluid across the walls."""
    tank = cfg.scene.walls[k]
    try:
        return tank.shape().mirror(points)
    except ValueError as exc:  # a wall of imported points
        raise ConfigError(f"{cfg.source}: scene.walls.{k}.{tank.kind()}: {exc}, which the boundary plugin "
                          f"{cfg.data['physics']['boundary']['name']} needs (dynamic_particles does not)") from None


def _set_block_states(cfg: ResolvedConfig, ctx: SceneContext, fields: dict[str, np.ndarray], sizes: list[int]) -> None:
    """Each fluid block's own spacing (mass m = rho dx^D and h = h_factor dx), density, pressure
    and velocity, where the config gives them."""
    kernel = cfg.plugins["kernel"]
    eos = cfg.plugins["eos"]
    assert isinstance(kernel, KernelPlugin) and isinstance(eos, EOSPlugin)
    start = 0
    for index, (block, size) in enumerate(zip(cfg.scene.fluid, sizes)):
        part = slice(start, start + size)
        start += size
        spacing = block.dx or cfg.scene.dx
        k = ctx.block_materials[index]
        density = block.density or ctx.material_densities[k]
        fields["m"][part] = geometry.particle_mass(density, spacing, ctx.dimension)
        fields["h"][part] = kernel.h_factor * spacing
        if block.density is not None:
            fields["rho"][part] = density
        if block.pressure is not None:
            rho, e = eos.members[k].initial_state(fields["rho"][part], np.full(size, block.pressure), eos.member_context(k, ctx))
            fields["rho"][part] = rho
            if "e" in fields:
                fields["e"][part] = e
        if block.velocity is not None:
            fields["v"][part] = block.velocity


def _set_wall_velocities(cfg: ResolvedConfig, fields: dict[str, np.ndarray]) -> None:
    """The prescribed velocity of each wall (a lid's, or a moving wall's at t = 0), given to its
    particles and kept in the prescribed-velocity field where a boundary plugin has one."""
    for k, tank in enumerate(cfg.scene.walls):
        mine = fields[WALL_ENTRY] == k
        if k in cfg.wall_motions:
            fields["v"][mine] = cfg.wall_motions[k].pose(0.0).place(fields["x"][mine])[1]
        elif tank.velocity is not None:
            fields["v"][mine] = tank.velocity
    if WALL_VELOCITY_FIELD in fields:
        walls = fields["kind"] == BOUNDARY
        fields[WALL_VELOCITY_FIELD][walls] = fields["v"][walls]


@dataclass
class MovingWall:
    """The particles of one ``scene.walls`` entry with a motion plugin, by id, at their initial positions."""

    ids: np.ndarray
    x0: np.ndarray
    mirror0: np.ndarray | None
    mirror_map0: np.ndarray | None
    motion: WallMotionPlugin

    @classmethod
    def of_entry(cls, fields: dict[str, np.ndarray], k: int, motion: WallMotionPlugin) -> MovingWall:
        order = np.argsort(fields["id"])
        mine = order[fields[WALL_ENTRY][order] == k]
        mirror = fields[MIRROR_FIELD][mine].copy() if MIRROR_FIELD in fields else None
        maps = fields[MIRROR_MAP_FIELD][mine].copy() if MIRROR_MAP_FIELD in fields else None
        return cls(fields["id"][mine], fields["x"][mine].copy(), mirror, maps, motion)

    def place(self, fields: dict[str, np.ndarray], t: float) -> None:
        """Put the wall where its motion has it at time t, with the motion's velocity and acceleration."""
        where = np.empty(len(fields["id"]), dtype=np.int64)
        where[fields["id"]] = np.arange(len(fields["id"]))
        index = where[self.ids]
        pose = self.motion.pose(t)
        fields["x"][index], velocity, acceleration = pose.place(self.x0)
        fields["v"][index] = velocity
        if self.mirror0 is not None:
            fields[MIRROR_FIELD][index] = pose.place(self.mirror0)[0]
        if self.mirror_map0 is not None:
            fields[MIRROR_MAP_FIELD][index] = pose.turned(self.mirror_map0)
        if WALL_VELOCITY_FIELD in fields:
            fields[WALL_VELOCITY_FIELD][index] = velocity
        if WALL_ACCELERATION_FIELD in fields:
            fields[WALL_ACCELERATION_FIELD][index] = acceleration


def _check_domain(cfg: ResolvedConfig, ctx: SceneContext, x: np.ndarray) -> None:
    """Every particle starts inside the domain; a periodic axis holds a whole number of
    particle spacings (no seam) and is long enough for minimum-image pairs."""
    domain = cfg.scene.domain
    if domain is None:
        return
    outside = ~np.all((x >= np.asarray(domain.lower)) & (x <= np.asarray(domain.upper)), axis=1)
    if outside.any():
        raise ConfigError(f"scene.domain: {int(outside.sum())} particles (fluid or wall) lie outside the domain "
                          f"(first at {np.round(x[outside][0], 4).tolist()})")
    kernel = cfg.plugins["kernel"]
    assert isinstance(kernel, KernelPlugin)
    coarsest = max([cfg.scene.dx, *(b.dx for b in cfg.scene.fluid if b.dx)])
    reach = 2.0 * kernel.support * kernel.h_factor * coarsest * (1.0 + cfg.run.neighbour_skin)
    for axis, length in enumerate(ctx.period):
        if length == 0.0:
            continue
        spacings = length / ctx.dx
        if abs(spacings - round(spacings)) > 1e-6 * spacings:
            raise ConfigError(f"scene.domain: periodic axis {axis} is {length} m long, not a whole number of "
                              f"particle spacings dx = {ctx.dx} m (the lattice would have a seam)")
        if length < reach:
            raise ConfigError(f"scene.domain: periodic axis {axis} is {length} m long, shorter than twice the "
                              f"neighbour search radius ({reach:.4g} m)")


def _warn_thin_walls(cfg: ResolvedConfig, ctx: SceneContext) -> None:
    """Walls whose particles enter the kernel sums should be as thick as the kernel support, or a
    fluid particle next to them, most of all in a corner, sees a truncated wall and can get in.
    (At exactly the support the outer layer adds nothing to the sums: it held the hydrostatic tank
    with Wendland C2, but let a particle into a corner with quartic Lucy and normalised summation.)"""
    kernel, boundary = cfg.plugins["kernel"], cfg.plugins["boundary"]
    assert isinstance(kernel, KernelPlugin) and isinstance(boundary, BoundaryPlugin)
    support = kernel.support * ctx.h
    for k, tank in enumerate(cfg.scene.walls):
        if boundary.walls_in_sums and tank.layers * cfg.scene.dx < support * (1 - 1e-9):
            log.warning("%s: scene.walls.%d: %d layers (%.4g m) are thinner than the kernel support %.4g m; "
                        "fluid may leak through the wall (use more than %d layers)", cfg.source, k, tank.layers,
                        tank.layers * cfg.scene.dx, support, int(support / cfg.scene.dx + 1e-9))


def outside_solids(points: np.ndarray, solids: list[geometry.SolidBody]) -> np.ndarray:
    """The fluid sites outside every solid wall: a solid in the water (an obstacle, a pile, a
    breakwater) displaces the fluid a block would put where it stands, as a body placed in a
    filled tank does."""
    inside = np.zeros(len(points), dtype=bool)
    for solid in solids:
        inside |= solid.inside(points)
    return np.ascontiguousarray(points[~inside])


def _check_fluid_placement(cfg: ResolvedConfig, fluid: np.ndarray) -> None:
    """Fluid blocks' bounds must not overlap (particles would coincide), nor the fluid reach
    outside the walls or behind one (solids have displaced it already)."""
    bounds = [r.bounds() for r in cfg.scene.fluid_regions()]
    for a in range(len(bounds)):
        for b in range(a + 1, len(bounds)):
            lo = np.maximum(bounds[a][0], bounds[b][0])
            hi = np.minimum(bounds[a][1], bounds[b][1])
            if np.all(hi > lo):
                raise ConfigError(f"{cfg.source}: scene.fluid.{a} and scene.fluid.{b} overlap")
    boxes = [t.shape() for t in cfg.scene.walls if t.inner is not None]
    if boxes:
        enclosed = np.zeros(len(fluid), dtype=bool)
        for box in boxes:
            enclosed |= box.encloses(fluid)
        if not enclosed.all():
            raise ConfigError(
                f"{cfg.source}: scene.fluid: {int((~enclosed).sum())} fluid particles lie outside every "
                f"wall's inner box (first at {np.round(fluid[~enclosed][0], 4).tolist()})"
            )
    for k, tank in enumerate(cfg.scene.walls):
        shape = tank.shape()
        if isinstance(shape, geometry.SolidBody):  # outside_solids has taken its fluid out already
            continue
        inside = shape.behind(fluid, tank.layers * cfg.scene.dx)
        if inside.any():
            raise ConfigError(f"{cfg.source}: scene.walls.{k}: {int(inside.sum())} fluid particles lie in the wall "
                              f"(first at {np.round(fluid[inside][0], 4).tolist()})")


def check_scene(cfg: ResolvedConfig) -> None:
    """Everything about a config that needs the scene built: run by validation, before any output."""
    try:
        with np.errstate(all="ignore"):
            ctx = scene_context(cfg)
            fields = build_particles(cfg, ctx)
            for family, plugin in cfg.plugins.items():
                plugin.check_scene(ctx, fields)
                _check_runtime_parameters(family, plugin.runtime_parameters(ctx))
            Probes.from_config(cfg, fields)  # the fields they sample exist in this scheme
    except ConfigError as exc:
        message = str(exc)
        raise ConfigError(message if message.startswith(cfg.source) else f"{cfg.source}: {message}") from None
    except (OverflowError, ZeroDivisionError, FloatingPointError) as exc:  # Python float arithmetic on config values
        raise ConfigError(f"{cfg.source}: the config's values overflow the scene's arithmetic ({exc}); check the "
                          "largest and smallest numbers it gives") from None


def _check_runtime_parameters(family: str, params: tuple[float, ...]) -> None:
    """The numbers a plugin hands its compiled terms must be finite (infinite cut-offs excepted)."""
    flat = np.asarray(_flattened(params), dtype=float)
    if np.any(np.isnan(flat) | np.isposinf(flat)):
        raise ConfigError(f"physics.{family}: its parameters give non-finite numbers for this scene {params}; "
                          "check the values of physics." + family)


def _flattened(values: tuple[Any, ...]) -> list[float]:
    """The numbers of a run-time tuple, a slot of several members' tuples included."""
    return [v for item in values for v in (_flattened(item) if isinstance(item, tuple) else [item])]


def fluid_surface(cfg: ResolvedConfig, up: np.ndarray, x: np.ndarray, reach: float) -> np.ndarray:
    """Height of the free surface above each point: the highest top of the fluid blocks over it,
    or, for a point beside every block within ``reach`` of one (a side wall), of the nearest
    blocks; -inf (dry) for a point farther than that from every block (the floor and far wall of
    a dam break, which no fluid reaches at t = 0). With gravity along no axis, the highest top of
    all blocks."""
    bounds = [r.bounds() for r in cfg.scene.fluid_regions()]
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


def hydrostatic_density(cfg: ResolvedConfig, ctx: SceneContext, x: np.ndarray, material: np.ndarray) -> np.ndarray:
    """Density at rest under gravity: the EOS inverted at p = rho0 |g| depth below the surface of
    the water over each particle (zero above it): a reservoir next to a shallower basin starts
    with each at its own depth, and a wall particle farther than the kernel support from every
    fluid block at ambient pressure (it has no fluid neighbour to hold it up). Blocks of another
    material add (rho_k - rho0) |g| times the part of their height above the particle, for the
    particles below them: the weight of the layers above, heavy or light. Each particle's
    density is then its own material's EOS inverted."""
    g = np.asarray(ctx.gravity)
    up = -g / np.linalg.norm(g)
    kernel = cfg.plugins["kernel"]
    assert isinstance(kernel, KernelPlugin)
    depth = np.maximum(fluid_surface(cfg, up, x, kernel.support * ctx.h) - x @ up, 0.0)
    weight = ctx.rho0 * depth
    for region, k in zip(cfg.scene.fluid_regions(), ctx.block_materials):
        if k > 0:
            weight += (ctx.material_densities[k] - ctx.rho0) * layer_above(*region.bounds(), up, x)
    pressure = np.linalg.norm(g) * weight
    eos = cfg.plugins["eos"]
    assert isinstance(eos, EOSPlugin)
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


def _padded(values: tuple[Any, ...]) -> tuple[Any, ...]:
    """Run-time parameters as a non-empty float tuple (one numba type per length); a tuple of
    such tuples for a slot with one plugin per material."""
    return tuple(_padded(v) if isinstance(v, tuple) else float(v) for v in values) or (0.0,)


@dataclass
class Evaluator:
    """Calls the compiled passes: fills ``state.rates`` for the current ``state.fields``."""

    scheme: CompiledScheme
    search: NeighbourSearchPlugin
    kernel_sigma: float
    kernel_support: float
    skin: float
    lower: np.ndarray
    period: np.ndarray
    params: list[tuple[float, ...]]
    gravity: tuple[float, ...]
    intervals: dict[str, int] = field(default_factory=dict)
    """Family -> steps between two runs of its periodic passes."""
    scratch: dict[str, np.ndarray] = field(default_factory=dict)
    """Where sum passes write their fields until every particle is done (one array per field)."""
    neighbours: NeighbourList | None = None
    mirror_neighbours: NeighbourList | None = None
    """The fluid near each wall particle's mirror point, rebuilt with ``neighbours``: a mirror point
    moves only with its wall particle, whose displacement the Verlet list's check includes; for
    ``mirror_fluid`` terms."""
    rebuilds: int = 0
    stepped: list[int] = field(default_factory=list)
    """Indices into ``params`` of the plugins that take the step size as a last parameter."""
    time_step: float = 0.0
    """Size of the step being taken (the last one between steps), for the ``stepped`` plugins."""
    timed: list[int] = field(default_factory=list)
    """Indices into ``params`` of the plugins that take the simulated time as a last parameter."""
    time: float = 0.0
    """Simulated time of the evaluations: mid-step during a step, the state's time between steps."""

    def support_radius(self, h: np.ndarray) -> float:
        """The largest kernel support radius of any particle (what the search must cover)."""
        radius = self.kernel_support * float(h[0] if self.scheme.source.uniform_h else h.max())
        if not np.isfinite(radius):
            raise InstabilityError("non-finite smoothing length")
        return radius

    def neighbour_list(self, fields: dict[str, np.ndarray]) -> NeighbourList:
        """The Verlet list, rebuilt once a pair within the support could be missing from it."""
        x = fields["x"]
        radius = self.support_radius(fields["h"])
        if self.neighbours is None or not is_valid(self.neighbours, x, radius, self.period):
            active = fields["kind"] != OUTSIDE
            self.neighbours = build_neighbour_list(self.search.find, x, radius, self.skin, self.lower, self.period, active)
            self.rebuilds += 1
            if MIRROR_FIELD in fields:
                kind = fields["kind"]
                start, index = point_neighbours(fields[MIRROR_FIELD], kind == BOUNDARY, x, radius + self.skin,
                                                self.lower, self.period, kind == FLUID)
                self.mirror_neighbours = NeighbourList(start, index, self.neighbours.x_built, radius, self.skin)
        return self.neighbours

    def pass_arguments(self, fields: dict[str, np.ndarray]) -> dict[str, list[Any]]:
        """The leading arguments of the compiled passes, for each neighbour list a pass may walk."""
        nl = self.neighbour_list(fields)
        common: list[Any] = [fields[name] for name in self.scheme.source.fields]
        params = list(self.params)
        for k in self.stepped:
            params[k] = params[k] + (self.time_step,)
        for k in self.timed:
            params[k] = params[k] + (self.time,)
        lists = {"particles": nl, "mirrors": self.mirror_neighbours or nl}
        return {kind: common + [lst.start, lst.index, self.period, self.kernel_sigma, *params] for kind, lst in lists.items()}

    def run_passes(self, passes: list[PassPlan], fields: dict[str, np.ndarray], arguments: dict[str, list[Any]]) -> None:
        """Call sum and particle passes in order; a sum pass's fields change once it is done."""
        for plan in passes:
            compiled = getattr(self.scheme.module, plan.name)
            common = arguments[plan.neighbours]
            if plan.kind == "particle":
                compiled(*common)
                continue
            outputs = [self.scratch[t] for t in plan.targets]
            compiled(*common, *outputs)
            for target, new in zip(plan.targets, outputs):
                np.copyto(fields[target], new)

    def __call__(self, state: State) -> None:
        f = state.fields
        arguments = self.pass_arguments(f)
        *passes, force = self.scheme.source.passes
        self.run_passes(passes, f, arguments)
        r = state.rates
        getattr(self.scheme.module, force.name)(*arguments["particles"], self.gravity, r["dv"],
                                                *(r[t] for t in force.targets), r["nn"], r["rmin"])

    def run_periodic(self, state: State) -> None:
        """Run the periodic passes due after ``state.step`` steps (a density filter every N steps)."""
        for family, passes in self.scheme.source.periodic.items():
            if state.step % self.intervals[family] == 0:
                f = state.fields
                self.run_passes(passes, f, self.pass_arguments(f))


def threaded(cfg: ResolvedConfig) -> bool:
    """Whether the passes are compiled for numba's threads (``run.parallel``): on one thread
    (a pytest-xdist or study worker's share) a serial build steps as fast and compiles in a
    third to a half of the time."""
    if cfg.run.parallel != "auto":
        return cfg.run.parallel == "always"
    return numba.get_num_threads() > 1


def prepare(cfg: ResolvedConfig) -> tuple[State, Evaluator, SceneContext]:
    """Particles, compiled passes and context of a config, ready to step."""
    ctx = scene_context(cfg)
    fields = build_particles(cfg, ctx)
    plugins = cfg.plugins
    period = np.asarray(ctx.period, dtype=float)
    h = fields["h"]
    scheme = load_scheme(plugins, ctx.dimension, tuple(bool(length > 0) for length in period),
                         one_h=bool(h.size) and bool(np.all(h == h[0])), parallel=threaded(cfg))
    kernel = plugins["kernel"]
    search = plugins["neighbour_search"]
    assert isinstance(kernel, KernelPlugin) and isinstance(search, NeighbourSearchPlugin)
    n, dim = fields["x"].shape
    families = scheme.source.families_with_terms
    params = [_padded(plugins[family].runtime_parameters(ctx)) for family in families]
    stepped = [k for k, family in enumerate(families) if plugins[family].uses_time_step]
    timed = [k for k, family in enumerate(families) if plugins[family].uses_time]
    domain = cfg.scene.domain
    evaluator = Evaluator(
        scheme,
        search,
        kernel.normalisation(dim),
        kernel.support,
        cfg.run.neighbour_skin * kernel.support * float(fields["h"].max()),
        np.asarray(domain.lower if domain else np.zeros(dim), dtype=float),
        period,
        params,
        ctx.gravity,
        {family: plugins[family].interval_steps() for family in scheme.source.periodic},
        {t: np.empty_like(fields[t]) for t in scheme.source.sum_targets},
        stepped=stepped,
        timed=timed,
    )
    rates: dict[str, np.ndarray] = {"dv": np.zeros((n, dim)), "nn": np.zeros(n, dtype=np.int64), "rmin": np.zeros(n)}
    rates.update({t: np.zeros((n, dim) if t in VECTOR_RATES else n) for t in scheme.source.force_targets})
    return State(fields, rates, dict(scheme.source.rates)), evaluator, ctx


def leaked_particles(state: State, cfg: ResolvedConfig) -> np.ndarray:
    """Mask of the fluid particles inside or behind a wall (beyond a closed side of a wall's inner box, or on a
    polyline's wall side within its rows; moving with the wall)."""
    f = state.fields
    x = f["x"][f["kind"] == FLUID]
    leaked = np.zeros(len(x), dtype=bool)
    for k, tank in enumerate(cfg.scene.walls):
        at_start = cfg.wall_motions[k].pose(state.time).to_start(x) if k in cfg.wall_motions else x
        leaked |= tank.shape().behind(at_start, tank.layers * cfg.scene.dx)
    mask = np.zeros(len(f["x"]), dtype=bool)
    mask[f["kind"] == FLUID] = leaked
    return mask


def diagnostics_row(state: State, ctx: SceneContext, dt: float, limit: str, wall: float,
                    rebuilds: int) -> dict[str, Any]:
    """Conserved and monitored quantities of the fluid at the current time.

    The mechanical energy is kinetic plus gravitational (-m g . x, along non-periodic axes only:
    along a periodic axis a body force has no potential); the elastic energy of the weakly
    compressible fluid is not included. Particles that left the domain are not fluid any more.
    """
    gravity = ctx.potential_gravity
    f = state.fields
    fluid = f["kind"] == FLUID
    m = f["m"][fluid]
    v = f["v"][fluid]
    speed = np.sqrt((v * v).sum(axis=1))
    nn = state.rates["nn"][fluid]
    kinetic = float(0.5 * (m * speed**2).sum())
    potential = float(-(m * (f["x"][fluid] @ gravity)).sum())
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
        **_energy_terms(f, fluid, kinetic),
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


def _energy_terms(f: dict[str, np.ndarray], fluid: np.ndarray, kinetic: float) -> dict[str, float]:
    """Internal and total (kinetic plus internal) energy of the fluid, where e is a field."""
    if "e" not in f:
        return {}
    internal = float((f["m"][fluid] * f["e"][fluid]).sum())
    return {"internal_energy": internal, "total_energy": kinetic + internal}


@dataclass
class Simulation:
    """A scene ready to step: state, compiled passes and the integrator of a config.

    ``state.rates`` always hold the rates of the current state, so ``dt`` and the
    diagnostics of the current time are available between steps.
    """

    cfg: ResolvedConfig
    state: State
    evaluate: Evaluator
    ctx: SceneContext
    dt: float = 0.0
    dt_limit: str = ""
    dt_first: float = 0.0
    moving_walls: list[MovingWall] = field(default_factory=list)
    health: Health | None = None
    """The checks of ``run.health``, set up by ``from_config`` once the first rates exist."""

    @functools.cached_property
    def diffusivity(self) -> float:
        """The largest diffusion coefficient of the chosen plugins (viscosity, conduction): a
        property of the plugins and the scene, so found once, not every step."""
        return max(plugin.diffusivity(self.ctx) for plugin in self.cfg.plugins.values())

    @classmethod
    def from_config(cls, cfg: ResolvedConfig) -> Simulation:
        state, evaluate, ctx = prepare(cfg)
        moving = [MovingWall.of_entry(state.fields, k, motion) for k, motion in cfg.wall_motions.items()]
        sim = cls(cfg, state, evaluate, ctx, moving_walls=moving)
        sim.refresh()
        sim.dt_first = sim.dt
        eos = cfg.plugins["eos"]
        assert isinstance(eos, EOSPlugin)
        sim.health = Health(cfg.run.health, state, ctx, weakly_compressible=eos.weakly_compressible,
                            walls_move=bool(moving) or any(t.velocity is not None for t in cfg.scene.walls))
        return sim

    def refresh(self) -> None:
        """Recompute the rates and the next time step for the current fields."""
        self.evaluate.time = self.state.time
        self.evaluate(self.state)
        timestep = self.cfg.plugins["timestep"]
        assert isinstance(timestep, TimestepPlugin)
        self.dt, self.dt_limit = timestep.time_step(self.state, self.ctx, self.diffusivity)

    def advance(self, t_stop: float = np.inf) -> float:
        """One step of the integrator, not beyond ``t_stop``; returns the step size taken."""
        integrator = self.cfg.plugins["integrator"]
        assert isinstance(integrator, IntegratorPlugin)
        dt = min(self.dt, t_stop - self.state.time)
        self.evaluate.time_step = dt
        self.evaluate.time = self.state.time + 0.5 * dt
        self._place_walls(self.evaluate.time)
        try:
            if self.state.step % SORT_EVERY == 0:
                self.sort_by_cell()
            integrator.step(self.state, dt, self.evaluate)
        except InstabilityError as exc:  # raised inside an evaluation, e.g. by the neighbour search
            if self.health is not None:
                self.health.check_finite(self.state)
            raise InstabilityError(f"check 'neighbour search' failed at step {self.state.step + 1}, "
                                   f"t = {self.state.time + dt:.6g} s: {exc}") from None
        self.state.time += dt
        self.state.step += 1
        self._place_walls(self.state.time)
        self._absorb(dt)
        if self.health is not None:
            self.health.after_step(self.state)
        self._apply_domain()
        self.evaluate.run_periodic(self.state)
        self.refresh()
        self._check_time_step()
        return dt

    def _place_walls(self, t: float) -> None:
        """Move the walls with a motion law to time t: at mid-step for the evaluations within a
        step (the time of the symplectic and predictor-corrector schemes' mid-step evaluation),
        at the step's end for the rates after it. Their particles are not integrated."""
        for wall in self.moving_walls:
            wall.place(self.state.fields, t)

    def _absorb(self, dt: float) -> None:
        """Let the scene's absorbers act on the fluid after a step of dt."""
        if not self.cfg.absorbers:
            return
        f = self.state.fields
        fluid = np.flatnonzero(f["kind"] == FLUID)
        x, v = f["x"][fluid], f["v"][fluid]
        for absorber in self.cfg.absorbers:
            absorber.absorb(x, v, dt)
        f["v"][fluid] = v

    def _apply_domain(self) -> None:
        """Wrap positions along periodic axes; take particles that left the domain out of the run."""
        domain = self.cfg.scene.domain
        if domain is None:
            return
        f = self.state.fields
        x = f["x"]
        lower, period = self.evaluate.lower, self.evaluate.period
        for axis in np.flatnonzero(period > 0):
            x[:, axis] = lower[axis] + np.mod(x[:, axis] - lower[axis], period[axis])
        closed = period == 0
        if not closed.any():
            return
        upper = np.asarray(domain.upper)
        left = (f["kind"] != OUTSIDE) & np.any((x[:, closed] < lower[closed]) | (x[:, closed] > upper[closed]), axis=1)
        if left.any():
            f["kind"][left] = OUTSIDE
            f["v"][left] = 0.0
            for rate in self.state.rates.values():
                rate[left] = 0
            self.evaluate.neighbours = None
            if self.health is not None:
                self.health.left_domain(self.state, left)

    def _check_time_step(self) -> None:
        """A collapsing time step means the run has gone unstable: stop instead of crawling."""
        floor = self.cfg.run.min_dt_fraction * self.dt_first
        if not self.dt >= floor:  # also catches NaN
            s = self.state
            worst = int(np.argmax(np.sqrt((s.rates["dv"] ** 2).sum(axis=1))))
            raise InstabilityError(
                f"check 'time step' failed at step {s.step}, t = {s.time:.6g} s: dt = {self.dt:.3g} s "
                f"({self.dt_limit} condition) fell below {self.cfg.run.min_dt_fraction:g} of the first dt "
                f"{self.dt_first:.3g} s; largest acceleration on particle id {int(s.fields['id'][worst])} "
                f"at {np.round(s.fields['x'][worst], 4).tolist()}"
            )

    def sort_by_cell(self) -> None:
        """Store particles in cell order, so that neighbours are near in memory.

        Permutes every field and rate in place; ``id`` keeps each particle's identity and
        snapshots are written in id order.
        """
        f = self.state.fields
        order = build_cells(f["x"], self.evaluate.support_radius(f["h"]), self.evaluate.lower, self.evaluate.period).order
        for arrays in (self.state.fields, self.state.rates, self.state.memory):
            for array in arrays.values():
                array[:] = array[order]
        self.evaluate.neighbours = None  # its indices refer to the old order

    def diagnostics(self, wall: float) -> dict[str, Any]:
        row = diagnostics_row(self.state, self.ctx, self.dt, self.dt_limit, wall, self.evaluate.rebuilds)
        leaked = leaked_particles(self.state, self.cfg)
        row["leaked_particles"] = int(leaked.sum())
        if leaked.any() and self.health is not None:
            self.health.leaked(self.state, leaked)
        return row
