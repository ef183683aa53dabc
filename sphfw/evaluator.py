"""The evaluator: calls a scheme's compiled passes on the particles, in order, and owns the
neighbour lists they walk (rebuilt by the neighbour search plugin when a pair could be missing)."""
from __future__ import annotations

import functools
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .assembly import CompiledScheme, PassPlan
from .errors import InstabilityError
from .neighbours import NeighbourList, build_neighbour_list, is_valid
from .particles import BOUNDARY, FLUID, OUTSIDE, State
from .plugin import MIRROR_FIELD, NeighbourSearchPlugin
from .runtime_parameters import clocked, with_clock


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
    params: dict[str, tuple[float, ...]]
    """The run-time tuples by the passes' argument name (``sphfw.runtime_parameters``)."""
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
    time_step: float = 0.0
    """Size of the step being taken (the last one between steps), for the tuples with a ``dt`` field."""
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
                start, index = self.search.near_points(fields[MIRROR_FIELD], kind == BOUNDARY, x, radius + self.skin,
                                                self.lower, self.period, kind == FLUID)
                self.mirror_neighbours = NeighbourList(start, index, self.neighbours.x_built, radius, self.skin)
        return self.neighbours

    def pass_arguments(self, fields: dict[str, np.ndarray]) -> dict[str, dict[str, Any]]:
        """What the compiled passes take, by argument name (``PassPlan.inputs``), for each
        neighbour list a pass may walk."""
        nl = self.neighbour_list(fields)
        values: dict[str, Any] = {name: fields[name] for name in self.scheme.source.fields}
        values.update(period=self.period, kernel_sigma=self.kernel_sigma, gravity=self.gravity)
        values.update(self.params)
        values.update({name: with_clock(self.params[name], takes, self.time_step, self.time)
                       for name, takes in self.clocked.items()})
        lists = {"particles": nl, "mirrors": self.mirror_neighbours or nl}
        return {kind: {**values, "nbr_start": lst.start, "nbr_index": lst.index} for kind, lst in lists.items()}

    @functools.cached_property
    def clocked(self) -> dict[str, tuple[bool, bool]]:
        """The tuples that take the step size or the time (``sphfw.runtime_parameters.clocked``)."""
        return clocked(self.params)

    @staticmethod
    def inputs(plan: PassPlan, arguments: dict[str, dict[str, Any]]) -> list[Any]:
        """The leading arguments of ``plan``'s compiled pass (before its outputs)."""
        values = arguments[plan.neighbours]
        return [values[name] for name in plan.inputs]

    def run_passes(self, passes: list[PassPlan], fields: dict[str, np.ndarray],
                   arguments: dict[str, dict[str, Any]]) -> None:
        """Call sum and particle passes in order; a sum pass's fields change once it is done."""
        for plan in passes:
            compiled = getattr(self.scheme.module, plan.name)
            inputs = self.inputs(plan, arguments)
            if plan.kind == "particle":
                compiled(*inputs)
                continue
            outputs = [self.scratch[t] for t in plan.targets]
            compiled(*inputs, *outputs)
            for target, new in zip(plan.targets, outputs):
                np.copyto(fields[target], new)

    def __call__(self, state: State) -> None:
        f = state.fields
        arguments = self.pass_arguments(f)
        *passes, force = self.scheme.source.passes
        self.run_passes(passes, f, arguments)
        r = state.rates
        getattr(self.scheme.module, force.name)(*self.inputs(force, arguments), r["dv"],
                                                *(r[t] for t in force.targets), r["nn"], r["rmin"])

    def run_periodic(self, state: State) -> None:
        """Run the periodic passes due after ``state.step`` steps (a density filter every N steps)."""
        for family, passes in self.scheme.source.periodic.items():
            if state.step % self.intervals[family] == 0:
                f = state.fields
                self.run_passes(passes, f, self.pass_arguments(f))
