"""Build a scene from a resolved config, evaluate the compiled passes, and run the time loop."""
from __future__ import annotations

import logging
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from . import geometry
from .assembly import PASS_FIELDS, CompiledScheme, load_scheme
from .config import ResolvedConfig
from .errors import ConfigError, InstabilityError
from .neighbours import NeighbourList, build_cells, build_neighbour_list, is_valid
from .particles import FLUID, State, make_particles
from .plugin import EOSPlugin, IntegratorPlugin, KernelPlugin, SceneContext, TimestepPlugin, ViscosityPlugin

log = logging.getLogger("sphfw")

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
    height = max(b.box.upper[axis] - b.box.lower[axis] for b in scene.fluid)
    ctx = SceneContext(dim, scene.dx, kernel.h_factor * scene.dx, scene.rho0, gravity, float(height))
    eos = cfg.plugins["eos"]
    assert isinstance(eos, EOSPlugin)
    ctx.sound_speed = eos.sound_speed(ctx)
    return ctx


def _expected_particles(cfg: ResolvedConfig) -> float:
    """Lattice sites in the fluid boxes and the walls' outer boxes, before generating them."""
    scene = cfg.scene

    def sites(lower: list[float], upper: list[float], pad: float = 0.0) -> float:
        return float(np.prod([(u - lo + 2 * pad) / scene.dx for lo, u in zip(lower, upper)]))

    fluid = sum(sites(b.box.lower, b.box.upper) for b in scene.fluid)
    walls = sum(sites(t.inner.lower, t.inner.upper, t.layers * scene.dx) for t in scene.walls)
    return fluid + walls


def build_particles(cfg: ResolvedConfig, ctx: SceneContext) -> dict[str, np.ndarray]:
    scene = cfg.scene
    dim = scene.dimension
    expected = _expected_particles(cfg)
    if expected > scene.max_particles:
        raise ConfigError(
            f"{cfg.source}: scene.dx: {scene.dx} m gives about {expected:.3g} particles, more than "
            f"scene.max_particles = {scene.max_particles}"
        )
    empty = np.zeros((0, dim))
    fluid = np.concatenate([geometry.filled_box(b.box.lower, b.box.upper, scene.dx) for b in scene.fluid] or [empty])
    walls = np.concatenate(
        [geometry.wall_layers(t.inner.lower, t.inner.upper, scene.dx, t.layers, t.open) for t in scene.walls] or [empty]
    )
    if len(fluid) == 0:
        raise ConfigError(f"{cfg.source}: scene.fluid: the fluid boxes hold no particle at dx = {scene.dx}")
    _check_fluid_placement(cfg, fluid)
    mass = geometry.particle_mass(scene.rho0, scene.dx, dim)
    fields = make_particles(fluid, walls, mass, scene.rho0, ctx.h)
    g = float(np.linalg.norm(ctx.gravity))
    if scene.hydrostatic_start and g > 0:
        fields["rho"][:] = hydrostatic_density(cfg, ctx, fields["x"])
    return fields


def _check_fluid_placement(cfg: ResolvedConfig, fluid: np.ndarray) -> None:
    """Fluid boxes must not overlap (particles would coincide) nor reach outside the walls."""
    blocks = cfg.scene.fluid
    for a in range(len(blocks)):
        for b in range(a + 1, len(blocks)):
            lo = np.maximum(blocks[a].box.lower, blocks[b].box.lower)
            hi = np.minimum(blocks[a].box.upper, blocks[b].box.upper)
            if np.all(hi > lo):
                raise ConfigError(f"{cfg.source}: scene.fluid.{a} and scene.fluid.{b} overlap")
    if cfg.scene.walls:
        enclosed = np.zeros(len(fluid), dtype=bool)
        for tank in cfg.scene.walls:
            enclosed |= geometry.inside_box(fluid, tank.inner.lower, tank.inner.upper)
        if not enclosed.all():
            raise ConfigError(
                f"{cfg.source}: scene.fluid: {int((~enclosed).sum())} fluid particles lie outside every "
                f"wall's inner box (first at {np.round(fluid[~enclosed][0], 4).tolist()})"
            )


def check_scene(cfg: ResolvedConfig) -> None:
    """Everything about a config that needs the scene built: run by validation, before any output."""
    try:
        build_particles(cfg, scene_context(cfg))
    except ConfigError as exc:
        message = str(exc)
        raise ConfigError(message if message.startswith(cfg.source) else f"{cfg.source}: {message}") from None


def hydrostatic_density(cfg: ResolvedConfig, ctx: SceneContext, x: np.ndarray) -> np.ndarray:
    """Density at rest under gravity: the EOS inverted at p = rho0 |g| depth (zero above the fluid)."""
    g = np.asarray(ctx.gravity)
    down = g / np.linalg.norm(g)
    surface = max(float(np.max(np.array([b.box.lower, b.box.upper]) @ -down)) for b in cfg.scene.fluid)
    depth = np.maximum(surface - x @ -down, 0.0)
    eos = cfg.plugins["eos"]
    assert isinstance(eos, EOSPlugin)
    return eos.density_for_pressure(ctx.rho0 * np.linalg.norm(g) * depth, ctx)


def _padded(values: tuple[float, ...]) -> tuple[float, ...]:
    """Run-time parameters as a non-empty float tuple (one numba type per length)."""
    return tuple(float(v) for v in values) or (0.0,)


@dataclass
class Evaluator:
    """Calls the compiled passes: fills ``state.rates`` for the current ``state.fields``."""

    scheme: CompiledScheme
    kernel_sigma: float
    support_radius: float
    skin: float
    params: list[tuple[float, ...]]
    gravity: tuple[float, ...]
    scratch: dict[str, np.ndarray] = field(default_factory=dict)
    neighbours: NeighbourList | None = None
    rebuilds: int = 0

    def neighbour_list(self, x: np.ndarray) -> NeighbourList:
        """The Verlet list, rebuilt once a particle has moved half the skin since the last build."""
        if self.neighbours is None or not is_valid(self.neighbours, x):
            self.neighbours = build_neighbour_list(x, self.support_radius, self.skin)
            self.rebuilds += 1
        return self.neighbours

    def __call__(self, state: State) -> None:
        f = state.fields
        nl = self.neighbour_list(f["x"])
        common = [f[name] for name in PASS_FIELDS]
        common += [nl.start, nl.index, self.kernel_sigma, *self.params]
        module = self.scheme.module
        if self.scheme.has_sum_pass:
            outputs = [self.scratch[t] for t in self.scheme.source.sum_targets]
            module.sum_pass(*common, *outputs)
            for target, new in zip(self.scheme.source.sum_targets, outputs):
                np.copyto(f[target], new)
        module.particle_pass(*common)
        r = state.rates
        module.force_pass(*common, self.gravity, r["dv"], *(r[t] for t in self.scheme.source.force_targets), r["nn"], r["rmin"])


def prepare(cfg: ResolvedConfig) -> tuple[State, Evaluator, SceneContext]:
    """Particles, compiled passes and context of a config, ready to step."""
    ctx = scene_context(cfg)
    fields = build_particles(cfg, ctx)
    plugins = cfg.plugins
    scheme = load_scheme(plugins, ctx.dimension)
    kernel = plugins["kernel"]
    assert isinstance(kernel, KernelPlugin)
    n, dim = fields["x"].shape
    params = [_padded(plugins[family].runtime_parameters(ctx)) for family in scheme.source.families_with_terms]
    support_radius = kernel.support * float(fields["h"].max())
    evaluator = Evaluator(
        scheme,
        kernel.normalisation(dim),
        support_radius,
        cfg.run.neighbour_skin * support_radius,
        params,
        ctx.gravity,
        {t: np.empty(n) for t in scheme.source.sum_targets},
    )
    rates: dict[str, np.ndarray] = {"dv": np.zeros((n, dim)), "nn": np.zeros(n, dtype=np.int64), "rmin": np.zeros(n)}
    rates.update({t: np.zeros(n) for t in scheme.source.force_targets})
    return State(fields, rates, dict(scheme.source.rates)), evaluator, ctx


def check_health(state: State) -> None:
    """Stop with exit code 3 at the first non-finite evolved value (full checks: issue 9)."""
    for name in state.evolved:
        arr = state.fields[name]
        bad = ~np.isfinite(arr if arr.ndim == 1 else arr.sum(axis=1))
        if bad.any():
            ids = state.fields["id"][bad][:10].tolist()
            raise InstabilityError(
                f"check 'finite' failed at step {state.step}, t = {state.time:.6g} s: "
                f"non-finite {name} for {int(bad.sum())} particles, first ids {ids}"
            )


def diagnostics_row(state: State, gravity: tuple[float, ...], dt: float, limit: str, wall: float,
                    rebuilds: int) -> dict[str, Any]:
    """Conserved and monitored quantities of the fluid at the current time.

    The mechanical energy is kinetic plus gravitational (-m g . x); the elastic energy of the
    weakly compressible fluid is not included.
    """
    f = state.fields
    fluid = f["kind"] == FLUID
    m = f["m"][fluid]
    v = f["v"][fluid]
    speed = np.sqrt((v * v).sum(axis=1))
    nn = state.rates["nn"][fluid]
    kinetic = float(0.5 * (m * speed**2).sum())
    potential = float(-(m * (f["x"][fluid] @ np.asarray(gravity))).sum())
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
        "max_speed": float(speed.max(initial=0.0)),
        "max_density": float((f["rho"][fluid]).max(initial=0.0)),
        "min_density": float((f["rho"][fluid]).min(initial=np.inf)),
        "neighbours_mean": float(nn.mean()) if nn.size else 0.0,
        "neighbours_min": int(nn.min(initial=0)),
        "neighbours_max": int(nn.max(initial=0)),
        "min_pair_distance": float(state.rates["rmin"].min(initial=np.inf)),
        "wall_time": wall,
        "neighbour_list_builds": rebuilds,
    }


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

    @classmethod
    def from_config(cls, cfg: ResolvedConfig) -> "Simulation":
        state, evaluate, ctx = prepare(cfg)
        sim = cls(cfg, state, evaluate, ctx)
        sim.refresh()
        sim.dt_first = sim.dt
        return sim

    def refresh(self) -> None:
        """Recompute the rates and the next time step for the current fields."""
        self.evaluate(self.state)
        timestep = self.cfg.plugins["timestep"]
        viscosity = self.cfg.plugins["viscosity"]
        assert isinstance(timestep, TimestepPlugin) and isinstance(viscosity, ViscosityPlugin)
        self.dt, self.dt_limit = timestep.time_step(self.state, self.ctx, viscosity.kinematic_viscosity(self.ctx))

    def advance(self, t_stop: float = np.inf) -> float:
        """One step of the integrator, not beyond ``t_stop``; returns the step size taken."""
        if self.state.step % SORT_EVERY == 0:
            self.sort_by_cell()
        integrator = self.cfg.plugins["integrator"]
        assert isinstance(integrator, IntegratorPlugin)
        dt = min(self.dt, t_stop - self.state.time)
        try:
            integrator.step(self.state, dt, self.evaluate)
        except InstabilityError as exc:  # raised inside an evaluation, e.g. by the neighbour search
            check_health(self.state)
            raise InstabilityError(f"check 'neighbour search' failed at step {self.state.step + 1}, "
                                   f"t = {self.state.time + dt:.6g} s: {exc}") from None
        self.state.time += dt
        self.state.step += 1
        check_health(self.state)
        self.refresh()
        self._check_time_step()
        return dt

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
        order = build_cells(self.state.fields["x"], self.evaluate.support_radius).order
        for arrays in (self.state.fields, self.state.rates):
            for array in arrays.values():
                array[:] = array[order]
        self.evaluate.neighbours = None  # its indices refer to the old order

    def diagnostics(self, wall: float) -> dict[str, Any]:
        return diagnostics_row(self.state, self.ctx.gravity, self.dt, self.dt_limit, wall, self.evaluate.rebuilds)
