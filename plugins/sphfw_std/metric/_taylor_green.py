"""What the Taylor–Green metrics read from a config: the vortex and the kinematic viscosity."""
from __future__ import annotations

from typing import Any

from sphfw.sdk import ConfigError


def vortex_and_viscosity(cfg: Any, metric: str) -> tuple[Any, float]:
    """The taylor_green initial condition's parameters (velocity, length, origin) and nu."""
    vortex = cfg.plugins["initial_condition"].params
    nu = getattr(cfg.plugins["viscosity"].params, "nu", None)
    if not all(hasattr(vortex, name) for name in ("velocity", "length", "origin")) or nu is None:
        raise ConfigError(f"metric {metric}: needs the taylor_green initial condition and a viscosity with nu")
    return vortex, float(nu)
