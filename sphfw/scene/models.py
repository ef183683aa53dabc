"""The ``scene`` section of a config: its dimension, spacing and fluid, the fluid blocks, further
materials, walls, absorbers and the domain, and the checks that need only the section itself."""
from __future__ import annotations

from pathlib import Path
from typing import Any, Literal

from pydantic import Field

from ..errors import ConfigError
from . import geometry
from .blocks import FluidBlock
from .shapes import Box, Strict
from .walls import Wall


class Material(Strict):
    """A further fluid of the scene: its reference density, equation of state and energy equation."""

    rho0: float = Field(gt=0, json_schema_extra={"unit": "kg/m^3"}, description="reference density (kg/m^3)")
    eos: str | dict[str, Any] | None = Field(
        None, json_schema_extra={"unit": "-"},
        description="its equation of state (a plugin name or section, as physics.eos); default physics.eos")
    energy: str | dict[str, Any] | None = Field(
        None, json_schema_extra={"unit": "-"},
        description="its energy equation (a plugin name or section, as physics.energy; none: its particles "
                    "evolve no internal energy); default physics.energy")


class Domain(Strict):
    """The region particles may occupy. Along a periodic axis a particle leaving at one side
    re-enters at the other; along the others a particle leaving the domain is taken out of the
    computation (counted in the diagnostics as ``particles_outside``)."""

    lower: list[float] = Field(json_schema_extra={"unit": "m"}, description="lower corner (m)")
    upper: list[float] = Field(json_schema_extra={"unit": "m"}, description="upper corner (m)")
    periodic: list[bool] = Field(default_factory=list, json_schema_extra={"unit": "-"},
                                 description="per axis: periodic or not; default none")


class Scene(Strict):
    dimension: Literal[1, 2, 3] = Field(json_schema_extra={"unit": "1"}, description="spatial dimension")
    dx: float = Field(gt=0, json_schema_extra={"unit": "m"}, description="initial particle spacing (m)")
    rho0: float = Field(1000.0, gt=0, json_schema_extra={"unit": "kg/m^3"},
                        description="reference density of the fluid (kg/m^3)")
    gravity: list[float] | None = Field(None, json_schema_extra={"unit": "m/s^2"},
                                        description="body acceleration (m/s^2); zero if omitted")
    fluid: list[FluidBlock] = Field(min_length=1, description="fluid regions")  # type: ignore[valid-type]
    materials: dict[str, Material] = Field(
        default_factory=dict,
        description="further fluids by name, besides the scene's own (scene.rho0, physics.eos), which the walls "
                    "are made of; a fluid block picks one with its material key")
    walls: list[Wall] = Field(default_factory=list, description="wall regions")  # type: ignore[valid-type]
    absorption: list[str | dict[str, Any]] = Field(
        default_factory=list, json_schema_extra={"unit": "-"},
        description="wave absorbers, absorption plugins (a name, or a mapping of name and parameters) acting on "
                    "the fluid after each step, e.g. a damping zone at the end of a flume; default none")
    domain: Domain | None = Field(None, description="bounded or periodic domain; default unbounded")
    max_particles: int = Field(
        10_000_000, ge=1, json_schema_extra={"unit": "1"},
        description="refuse scenes with more particles than this (a typo in dx must not exhaust memory); it can "
                    "lower, never raise, the runner's limit (SPHFW_MAX_PARTICLES or sphfw run --max-particles, "
                    "default 10^7)"
    )
    hydrostatic_start: bool = Field(
        True,
        json_schema_extra={"unit": "-"},
        description="start at the hydrostatic pressure rho0 |g| depth below the fluid surface over each "
        "particle (the highest block top above it; beside every block, the nearest blocks'); "
        "(with summation density the first kernel sum then sets the density); the initial_condition plugin "
        "computes it (each standard one does)",
    )

    def fluid_regions(self) -> list[geometry.Region]:
        """Each fluid block's geometry, at the block's own spacing."""
        return [block.region(block.dx or self.dx) for block in self.fluid]

    def check(self, source: str) -> None:
        """What the section must hold beyond its types: vectors of the scene's dimension, shapes
        that exist in it, files that read, materials that are defined. A file's path is made
        absolute (relative to the config's folder) on the way."""
        dim = self.dimension
        if self.gravity is not None and len(self.gravity) != dim:
            raise ConfigError(f"{source}: scene.gravity: needs {dim} components (scene.dimension = {dim})")
        base = Path(source).parent
        for k, block in enumerate(self.fluid):
            block.check(f"{source}: scene.fluid.{k}", dim, base, self.materials)
        if self.domain is not None:
            Box(lower=self.domain.lower, upper=self.domain.upper).check(f"{source}: scene.domain", dim)
            if self.domain.periodic and len(self.domain.periodic) != dim:
                raise ConfigError(f"{source}: scene.domain.periodic: needs {dim} entries (scene.dimension = {dim})")
        for k, wall in enumerate(self.walls):
            wall.check(f"{source}: scene.walls.{k}", dim, base)
