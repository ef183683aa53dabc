"""Health checks of a running scene: cheap reductions after every step, a clear stop when one fails.

After each step one pass over the particles (``fluid_reductions``) gathers what the
checks need: the extreme fluid densities, the largest Mach number |v|/c, the closest pair (from
the force pass's per-particle ``rmin``) and whether every evolved value is
finite; the energy check reads the fluid's energy (``sphfw.diagnostics.fluid_energy``). The checks compare those few numbers with the limits of ``run.health``; only when one
fires are the offending particles looked up, to name them. A check's action is ``fail`` (stop
with an InstabilityError: exit code 3, the message naming the check, step, time, particle ids
and positions; the runner keeps the snapshots written so far and dumps the state at failure to
``failure_state.h5``), ``warn`` (logged and shown on the terminal once, at its first firing,
and counted; ``summary_line`` gives the counts for the run's last line) or ``off``.

A snapshot is never written with non-finite evolved values, whatever ``finite``'s action
(``check_snapshot``): a warning lets a run go on past a NaN, not fill its output with them.
"""
from __future__ import annotations

import logging
import math
import sys
from typing import Any

import numpy as np
from numba import njit
from tqdm import tqdm

from .diagnostics import energy_of
from .errors import InstabilityError
from .particles import FLUID
from .plugin import MATERIAL_FIELD
from .settings import HealthSettings

log = logging.getLogger("sphfw")

REDUCED = ("density", "mach", "clumping", "energy", "neighbours")
"""The checks that read ``fluid_reductions`` (and, for the energy, ``diagnostics.fluid_energy``)."""
NAMED_PARTICLES = 5
"""Offending particles a message names (ids and positions)."""
H_MAX_FIELD = "h_max"
"""A per-particle bound of h that a smoothing-length plugin may bring (as an auxiliary field,
e.g. the variable smoothing lengths' ``h_max``): once a fluid particle's h reaches it, a warning
is logged and shown once (not a check: the plugin is doing what it was asked)."""


@njit(cache=True)
def fluid_reductions(kind, rho, v, c, rmin, h, nn, h_max):  # type: ignore[no-untyped-def]
    """Over the fluid: min rho, max rho, max |v|/c, min rmin, min h, max h, max and mean
    neighbour count, and how many particles have h at their bound ``h_max`` (empty when the
    scheme has no such field). One serial pass: at a few thousand particles a parallel launch
    and numpy's reductions of per-thread partials cost more than the pass, and at 10^6 particles
    it takes under 1 % of a step."""
    lo_rho, hi_rho, mach, closest = np.inf, -np.inf, 0.0, np.inf
    lo_h, hi_h, hi_nn, total_nn, fluid, bound = np.inf, 0.0, 0, 0, 0, 0
    for i in range(kind.shape[0]):
        if kind[i] != FLUID:
            continue
        lo_rho = min(lo_rho, rho[i])
        hi_rho = max(hi_rho, rho[i])
        speed2 = 0.0
        for a in range(v.shape[1]):
            speed2 += v[i, a] * v[i, a]
        mach = max(mach, math.sqrt(speed2) / c[i]) if c[i] > 0 else mach
        closest = min(closest, rmin[i])
        lo_h = min(lo_h, h[i])
        hi_h = max(hi_h, h[i])
        hi_nn = max(hi_nn, nn[i])
        total_nn += nn[i]
        fluid += 1
        if h_max.shape[0] and h[i] >= h_max[i]:
            bound += 1
    mean_nn = total_nn / fluid if fluid else 0.0
    return lo_rho, hi_rho, mach, closest, lo_h, hi_h, hi_nn, mean_nn, bound


class Health:
    """The checks of ``run.health`` for one simulation: ``after_step`` every step, ``left_domain``
    and ``leaked`` when the run loop finds particles outside the domain or behind a wall."""

    def __init__(self, settings: HealthSettings, state: Any, ctx: Any, weakly_compressible: bool,
                 walls_move: bool) -> None:
        self.settings = settings
        self.ctx = ctx
        self.actions = {
            "finite": settings.finite.action,
            "density": settings.density.action if weakly_compressible else "off",
            "mach": settings.mach.action if weakly_compressible else "off",
            "domain": settings.domain.action,
            "leakage": settings.leakage.action,
            "energy": settings.energy.action or ("off" if walls_move else "warn"),
            "clumping": settings.clumping.action,
            "neighbours": settings.neighbours.action,
        }
        self.gravity = ctx.potential_gravity
        self.warnings: dict[str, int] = {}
        self.start_energy, self.energy_scale = self._energy_reference(state)
        self.start_h, self.start_neighbours = self._neighbour_reference(state)
        self.h_max_noted = False
        """Whether the warning that h reached its bound (``H_MAX_FIELD``) was given."""

    def _neighbour_reference(self, state: Any) -> tuple[tuple[float, float], tuple[int, float]]:
        """The fluid's range of h at the start as the particles' spacing gives it,
        h_factor (m / rho)^(1/D) (h_factor = ctx.h / ctx.dx; m = rho_block dx_block^D, so this is
        each block's h_factor dx_block inside it), with the first evaluation's density: not the h
        of that evaluation, which a wrong smoothing length has already spoilt; and the (max,
        mean) neighbour count after that evaluation: the largest over every particle, walls
        included (a lone fluid particle thrown at a wall starts with one neighbour and meets a
        wall particle's count there), and at least a full stencil's; the mean over the fluid."""
        f = state.fields
        fluid = f["kind"] == FLUID
        with np.errstate(all="ignore"):
            h = self.ctx.h / self.ctx.dx * (f["m"][fluid] / f["rho"][fluid]) ** (1.0 / self.ctx.dimension)
        nn = state.rates["nn"] if "nn" in state.rates else np.zeros(len(fluid), dtype=np.int64)
        # a force-only wall counts no neighbours of its own: the count of a full stencil bounds
        # the reference from below, the lattice sites in a cube of side twice the widest shipped
        # support (3 h), (6 h/dx + 1)^D
        full_stencil = int((6.0 * self.ctx.h / self.ctx.dx + 1.0) ** self.ctx.dimension)
        return ((float(h.min(initial=np.inf)), float(h.max(initial=0.0))),
                (max(int(nn.max(initial=0)), full_stencil), float(nn[fluid].mean()) if fluid.any() else 0.0))

    def _energy_reference(self, state: Any) -> tuple[float, float]:
        """E(0) and the scale its growth is measured against: kinetic + gravitational energy
        above the lowest fluid particle + internal energy, all at t = 0 (each part >= 0)."""
        f = state.fields
        fluid = f["kind"] == FLUID
        m = f["m"][fluid]
        height = -(f["x"][fluid] @ self.gravity)
        kinetic, potential, internal = energy_of(f, self.gravity)
        lowest = height.min() if height.size else 0.0
        absolute_internal = float((m * np.abs(f["e"][fluid])).sum()) if "e" in f else 0.0
        start = kinetic + potential + internal
        scale = kinetic + (potential - lowest * float(m.sum())) + absolute_internal
        return start, scale

    def after_step(self, state: Any) -> None:
        """Every check that reads the state; an InstabilityError for the first that fails."""
        if self.actions["finite"] != "off":
            self.check_finite(state)
        f = state.fields
        if all(self.actions[check] == "off" for check in REDUCED) and (self.h_max_noted or H_MAX_FIELD not in f):
            return
        empty = np.zeros(0)
        low, high, mach, closest, lo_h, hi_h, hi_nn, mean_nn, bound = fluid_reductions(
            f["kind"], f["rho"], f["v"], f["c"], state.rates["rmin"], f["h"], state.rates["nn"],
            f.get(H_MAX_FIELD, empty))
        if bound and not self.h_max_noted:
            self._note_h_max(state, bound)
        self._check_neighbours(state, lo_h, hi_h, hi_nn, mean_nn)
        s = self.settings
        span = f"fluid density {low:.6g} to {high:.6g} kg/m^3"
        if MATERIAL_FIELD in f:  # each particle against its own material's rho0
            relative = f["rho"][f["kind"] == FLUID] / self.reference_density(f)[f["kind"] == FLUID]
            low, high = relative.min(initial=np.inf) * self.ctx.rho0, relative.max(initial=0.0) * self.ctx.rho0
            span = f"fluid density {low / self.ctx.rho0:.6g} to {high / self.ctx.rho0:.6g} times its material's rho0"
        if (low < s.density.lowest * self.ctx.rho0 or high > s.density.highest * self.ctx.rho0) and self._acts("density"):
            rho0 = self.reference_density(f)
            outside = (f["kind"] == FLUID) & ((f["rho"] < s.density.lowest * rho0) | (f["rho"] > s.density.highest * rho0))
            self._fire("density", state, f"{span}, outside [{s.density.lowest:g}, {s.density.highest:g}] rho0", outside)
        failing = mach > s.mach.fail_above
        if mach > s.mach.warn_above and self.actions["mach"] != "off" and self._acts("mach", None if failing else "warn"):
            limit = s.mach.fail_above if failing else s.mach.warn_above
            fast = (f["kind"] == FLUID) & (np.sqrt((f["v"] ** 2).sum(axis=1)) > limit * f["c"])
            self._fire("mach", state, f"Mach number {mach:.3g} above {limit:g} (weakly compressible limit)", fast,
                       None if failing else "warn")
        if closest < s.clumping.fraction * self.ctx.dx and self._acts("clumping"):
            close = (f["kind"] == FLUID) & (state.rates["rmin"] < s.clumping.fraction * self.ctx.dx)
            self._fire("clumping", state, f"two particles {closest:.3g} m apart, closer than "
                       f"{s.clumping.fraction:g} dx", close)
        energy = sum(energy_of(f, self.gravity)) if self.actions["energy"] != "off" else self.start_energy
        if self.energy_scale > 0 and energy - self.start_energy > s.energy.growth * self.energy_scale \
                and self._acts("energy"):
            growth = (energy - self.start_energy) / self.energy_scale
            self._fire("energy", state, f"the total energy grew by {growth:.3g} of its start's scale "
                       f"(limit {s.energy.growth:g}) in a scene without energy input", None)

    def _check_neighbours(self, state: Any, lo_h: float, hi_h: float, hi_nn: int, mean_nn: float) -> None:
        """'neighbours': h or neighbour counts far outside the start's range (``NeighboursCheck``)."""
        if self.actions["neighbours"] == "off":
            return
        limits = self.settings.neighbours
        ratio, counts = limits.h_ratio, limits.neighbour_ratio
        (h_lo0, h_hi0), (nn_hi0, nn_mean0) = self.start_h, self.start_neighbours
        h_outside, crowded, thinned = hi_h > ratio * h_hi0 or lo_h < h_lo0 / ratio, hi_nn > counts * nn_hi0, \
            mean_nn < nn_mean0 / counts
        if not (h_outside or crowded or thinned) or not self._acts("neighbours"):
            return
        f, fluid = state.fields, state.fields["kind"] == FLUID  # only now: the particles to name
        start = (f"(at the start {h_lo0:.4g} to {h_hi0:.4g} m, at most {nn_hi0} neighbours, {nn_mean0:.3g} "
                 f"on average)")
        if h_outside:
            outside = fluid & ((f["h"] > ratio * h_hi0) | (f["h"] < h_lo0 / ratio))
            self._fire("neighbours", state, f"fluid smoothing length {lo_h:.4g} to {hi_h:.4g} m, more than "
                       f"{ratio:g} times outside the start's range {start} (a variable h is bounded by "
                       "physics.smoothing_length.h_max; run.health.neighbours.h_ratio sets this limit)", outside)
        elif crowded:
            many = fluid & (state.rates["nn"] > counts * nn_hi0)
            self._fire("neighbours", state, f"{int(many.sum())} fluid particles with up to {hi_nn} neighbours, "
                       f"more than {counts:g} times the start's largest count of any particle {start}", many)
        else:
            few = fluid & (state.rates["nn"] < nn_mean0 / counts)
            self._fire("neighbours", state, f"the fluid's mean neighbour count fell to {mean_nn:.3g}, below the "
                       f"start's mean over {counts:g} {start}", few)

    def _note_h_max(self, state: Any, bound: int) -> None:
        """The warning, once, that h reached the bound a smoothing-length plugin put on it."""
        self.h_max_noted = True
        f = state.fields
        at = np.flatnonzero((f["kind"] == FLUID) & (f["h"] >= f[H_MAX_FIELD]))[:NAMED_PARTICLES]
        particles = f"{bound} fluid particle{'s' if bound != 1 else ''}"
        self._show(f"the smoothing length of {particles} reached its bound h_max = "
                   f"{float(f[H_MAX_FIELD][at[0]]):.4g} m at step {state.step}, t = {state.time:.6g} s (first ids "
                   f"{f['id'][at].tolist()} at {np.round(f['x'][at], 6).tolist()}): h stops following the "
                   "expansion there and the neighbour counts fall as it goes on (logged once); "
                   "physics.smoothing_length.h_max or h_max_expansion raise the bound, and the pair loops' cost "
                   "with it")

    def reference_density(self, f: dict[str, np.ndarray]) -> np.ndarray | float:
        """rho0, or each particle's material's rho0 in a scene of several materials."""
        if MATERIAL_FIELD in f:
            return np.asarray(self.ctx.material_densities)[f[MATERIAL_FIELD]]
        return self.ctx.rho0

    def _acts(self, check: str, action: str | None = None) -> bool:
        """Whether a check that fired is to name its particles: not off, and not a warning
        logged already (those are only counted: no particle lookup, no message, every step)."""
        action = action or self.actions[check]
        if action == "warn" and check in self.warnings:
            self.warnings[check] += 1
            return False
        return action != "off"

    def check_finite(self, state: Any) -> None:
        """'finite': every evolved value of every particle (the first field found fires, once a step)."""
        found = self._non_finite(state)
        if found:
            name, bad = found[0]
            self._fire("finite", state, f"non-finite {name} for {int(bad.sum())} particles", bad)

    @staticmethod
    def _non_finite(state: Any) -> list[tuple[str, np.ndarray]]:
        """Each evolved field with a value that is not finite, and the mask of its particles."""
        found = []
        for name in state.evolved:
            values = state.fields[name]
            if np.isfinite(values.sum()):  # a sum is NaN or Inf as soon as one value is
                continue
            found.append((name, ~np.isfinite(values if values.ndim == 1 else values.sum(axis=1))))
        return found

    def check_snapshot(self, state: Any) -> None:
        """Before a snapshot is written: an InstabilityError (exit code 3) if any evolved value is
        not finite, whatever the 'finite' check's action. With ``warn`` (or ``off``) a run may
        step on past a NaN, but a snapshot of NaNs is no result: the run stops there, its earlier
        snapshots kept and this state dumped to ``failure_state.h5`` by the runner."""
        found = self._non_finite(state)
        if found:
            detail = ", ".join(f"non-finite {name} for {int(bad.sum())} particles" for name, bad in found)
            self._fire("finite", state, f"{detail}, in the snapshot about to be written (a snapshot is never "
                       "written with non-finite values, whatever run.health.finite.action); the particles named are "
                       f"those of {found[0][0]}", found[0][1], "fail")

    def left_domain(self, state: Any, left: np.ndarray) -> None:
        self._fire("domain", state, f"{int(left.sum())} fluid particles left the domain (taken out of the run)", left)

    def leaked(self, state: Any, behind: np.ndarray) -> None:
        self._fire("leakage", state, f"{int(behind.sum())} fluid particles inside or behind a wall", behind)

    def _fire(self, check: str, state: Any, detail: str, particles: np.ndarray | None,
              action: str | None = None) -> None:
        action = action or self.actions[check]
        if action == "off":
            return
        where = ""
        if particles is not None and particles.any():
            picked = np.flatnonzero(particles)[:NAMED_PARTICLES]
            ids = state.fields["id"][picked].tolist()
            positions = np.round(state.fields["x"][picked], 6).tolist()
            where = f"; particles (first {len(ids)}) ids {ids} at {positions}"
        message = f"check '{check}' {{}} at step {state.step}, t = {state.time:.6g} s: {detail}{where}"
        if action == "fail":
            raise InstabilityError(message.format("failed"))
        self.warnings[check] = self.warnings.get(check, 0) + 1
        if self.warnings[check] == 1:
            self._show(message.format("warned") + " (further warnings of this check are counted, not shown)")

    @staticmethod
    def _show(message: str) -> None:
        """A warning in run.log and on the terminal (stderr, above a progress bar). Without any
        handler (a simulation stepped outside ``sphfw run``) logging's last resort prints it
        to stderr already."""
        handled = log.hasHandlers()
        log.warning(message)
        if handled:
            tqdm.write(f"sphfw: warning: {message}", file=sys.stderr)

    def summary(self) -> None:
        """Log how often each check warned (at the end of a run)."""
        for check, count in self.warnings.items():
            log.warning("check '%s' warned at %d steps", check, count)

    def summary_line(self) -> str | None:
        """The warnings of the run so far in one line, for the run's last message, e.g.
        '3 health warnings: clumping x 18,493 steps, mach x 2 steps, domain x 1 step' (each
        check once, with the number of steps it warned at); None if none warned."""
        if not self.warnings:
            return None
        counts = ", ".join(f"{check} x {count:,} step{'s' if count != 1 else ''}"
                           for check, count in self.warnings.items())
        total = len(self.warnings)
        return f"{total} health warning{'s' if total != 1 else ''}: {counts} (run.log has the first of each)"
