"""The size guard of a scene: refuse, before anything is allocated, more particles than the
config or the runner allows, or than the machine's memory holds."""
from __future__ import annotations

import os

import numpy as np

from ..errors import ConfigError
from . import geometry
from .models import Scene


def expected_particles(scene: Scene, regions: list[geometry.Region], walls: list[geometry.Wall]) -> float:
    """Lattice sites in the fluid blocks' bounds and the walls' outer boxes, before generating them."""

    def sites(lower: np.ndarray, upper: np.ndarray) -> float:
        return float(np.prod((upper - lower) / scene.dx))

    fluid = sum(sites(*r.bounds()) * (scene.dx / (b.dx or scene.dx)) ** scene.dimension
                for r, b in zip(regions, scene.fluid))
    walls = sum(wall.sites(scene.dx, entry.layers) for wall, entry in zip(walls, scene.walls))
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


def check_size(scene: Scene, source: str, expected: float) -> None:
    """Refuse, before anything is allocated, a scene of more particles than scene.max_particles or
    the runner's limit allow, or whose estimated memory exceeds what the machine has available."""
    outside = particle_limit()
    limit = min(scene.max_particles, outside)
    if expected > limit:
        which = (f"scene.max_particles = {scene.max_particles:,}" if limit == scene.max_particles else
                 f"the limit of {outside:,} ({PARTICLE_LIMIT_VARIABLE} or sphfw run --max-particles; a config's "
                 f"scene.max_particles cannot raise it)")
        raise ConfigError(f"{source}: scene.dx: {scene.dx} m gives about {expected:.3g} particles, more than {which}")
    need, available = expected * BYTES_PER_PARTICLE[scene.dimension], _available_memory()
    if available is not None and need > available:
        raise ConfigError(f"{source}: scene.dx: {scene.dx} m gives about {expected:.3g} particles, which need "
                          f"about {need / 2**30:.3g} GiB of memory; this machine has {available / 2**30:.3g} GiB "
                          "available")
