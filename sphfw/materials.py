"""Several fluids in one scene: one equation of state per material, chosen per particle.

A scene lists its further fluids under ``scene.materials`` (name -> reference density and EOS);
the scene's own fluid (``scene.rho0``, ``physics.eos``) is material 0, which the walls are made
of, and the others follow in their order. :class:`MaterialEOS` stands in the ``eos`` slot for
such a scene: the assembler asks it for its ``members`` and compiles each member's particle
terms behind ``if material[i] == k`` in the one particle pass that runs the EOS, each with its own
run-time tuple (its rho0, c0, ...). A scene of one material has no ``material`` field and no
branch: the EOS plugin itself sits in the slot.

Pairs between materials need no term of their own when the density and pressure forms are
the multiphase ones: the continuity equation in Colagrossi & Landrini's (2003, J. Comput. Phys.
191, 448-475, eq 2.6) form rho_i sum_j (m_j / rho_j) v_ij . grad_i W_ij (``density:
continuity``), which does not put a heavy neighbour's mass into a light particle's density, and
their pressure gradient -(1 / rho_i) sum_j (p_i + p_j) V_j grad_i W_ij (``pressure_gradient:
pressure_sum``), whose force between two particles does not depend on the density ratio.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from .errors import ConfigError
from .plugin import (
    MATERIAL_FIELD,
    EnergyPlugin,
    EOSPlugin,
    NoParameters,
    Plugin,
    SceneContext,
    Term,
)


class MaterialEOS(EOSPlugin):
    """The equations of state of a scene's materials (material 0 first: the scene's own fluid)."""

    def __init__(self, members: list[tuple[EOSPlugin, float]], names: list[str]) -> None:
        super().__init__(NoParameters())
        self.plugins = [plugin for plugin, _ in members]
        self.densities = tuple(float(rho0) for _, rho0 in members)
        self.names = ["", *names]
        for name, plugin in zip(["physics.eos", *(f"scene.materials.{n}.eos" for n in names)], self.plugins):
            if any(term.stage != "particle" for term in plugin.terms()):
                raise ConfigError(f"{name}: {type(plugin).__name__} evolves a field of its own (a force-stage "
                                  "term), which a material's equation of state cannot yet")
        self.weakly_compressible = all(plugin.weakly_compressible for plugin in self.plugins)

    @classmethod
    def combine(cls, members: list[Plugin], names: list[str], densities: list[float]) -> Plugin:
        """The slot's plugin for a scene of several materials (``Family.combine`` of the EOS)."""
        return cls([(plugin, rho0) for plugin, rho0 in zip(members, densities, strict=True)], names)  # type: ignore[misc]

    @property
    def members(self) -> list[EOSPlugin]:
        return self.plugins

    def member_context(self, k: int, ctx: SceneContext) -> SceneContext:
        """The scene as material k sees it: its reference density and the sound speed its EOS gives."""
        blocks = tuple(state for state, m in zip(ctx.block_states, ctx.block_materials) if m == k)
        own = replace(ctx, rho0=self.densities[k], block_states=blocks)
        own.sound_speed = self.plugins[k].sound_speed(own)
        return own

    def terms(self) -> list[Term]:
        """The walls' EOS terms (material 0), for plugins that ask what the walls' EOS computes;
        the assembler compiles every member's through ``members``."""
        return self.plugins[0].terms()

    def wall_state_term(self) -> Term | None:
        return self.plugins[0].wall_state_term()

    def sound_speed(self, ctx: SceneContext) -> float:
        """The largest of the materials' sound speeds (the time step must resolve the fastest)."""
        return max(self.member_context(k, ctx).sound_speed for k in range(len(self.plugins)))

    def runtime_parameters(self, ctx: SceneContext) -> tuple[tuple[float, ...], ...]:
        """One tuple per material, in material order: the passes' ``params_eos_m<k>``."""
        return tuple(plugin.runtime_parameters(self.member_context(k, ctx)) for k, plugin in enumerate(self.plugins))

    def density_for_pressure(self, p: np.ndarray, ctx: SceneContext) -> np.ndarray:
        """The walls' material's inverse: the pressure's density in material 0."""
        return self.plugins[0].density_for_pressure(p, self.member_context(0, ctx))

    def start(self, fields: dict[str, np.ndarray], ctx: SceneContext) -> None:
        """Each member's start on its own material's particles."""
        for k, plugin in enumerate(self.plugins):
            chosen = fields[MATERIAL_FIELD] == k
            own = {name: values[chosen] for name, values in fields.items()}
            plugin.start(own, self.member_context(k, ctx))
            for name, values in own.items():
                fields[name][chosen] = values

    def check_scene(self, ctx: SceneContext, fields: dict[str, np.ndarray]) -> None:
        for k, plugin in enumerate(self.plugins):
            plugin.check_scene(self.member_context(k, ctx), fields)


class MaterialEnergy(EnergyPlugin):
    """The energy equations of a scene whose materials differ in theirs (material 0 first).

    A material without one (``none``: a liquid whose EOS is barotropic) evolves no e: the
    assembler runs every term on de (the pressure work, viscous heating, heat conduction) only for
    the particles of the materials whose member evolves e, so the others carry e only as the
    field those need, frozen at its start.
    """

    def __init__(self, members: list[EnergyPlugin], names: list[str]) -> None:
        super().__init__(NoParameters())
        self.plugins = members
        self.names = ["", *names]

    @classmethod
    def combine(cls, members: list[Plugin], names: list[str], densities: list[float]) -> Plugin:
        """The slot's plugin for a scene of several materials (``Family.combine`` of the energy
        equation): the scene's own alone when every material has the same (one term each, no branch)."""
        own = members[0]
        if all(type(m) is type(own) and m.params == own.params for m in members):
            return own
        return cls(members, names)  # type: ignore[arg-type]

    @property
    def members(self) -> list[Plugin]:
        return list(self.plugins)

    def terms(self) -> list[Term]:
        """Every member's terms, for plugins that ask whether some material evolves e; the
        assembler compiles each member's through ``members``."""
        return [term for plugin in self.plugins for term in plugin.terms()]

    def runtime_parameters(self, ctx: SceneContext) -> tuple[tuple[float, ...], ...]:
        return tuple(plugin.runtime_parameters(ctx) for plugin in self.plugins)
