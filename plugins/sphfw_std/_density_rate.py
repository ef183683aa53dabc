"""Check shared by plugins that work on an evolved density (a helper module, not a plugin)."""
from __future__ import annotations

from sphfw.sdk import ConfigError, Plugin, registered_name


def check_density_rate(plugins: dict[str, Plugin], family: str, name: str, needs: str) -> None:
    """Raise ConfigError unless the chosen density plugin evolves rho through a force-stage rate
    ``drho`` (continuity density); ``needs`` says why the plugin ``name`` requires one."""
    density = plugins.get("density")
    terms = density.terms() if density is not None else []
    if not any(t.stage == "force" and t.rate_of == "rho" and t.target == "drho" for t in terms):
        chosen = registered_name("density", type(density)) if density is not None else "none"
        raise ConfigError(
            f"physics.{family}: {name} {needs} and needs density: continuity "
            f"(a density plugin whose force term has rate_of rho); density: {chosen} has no density rate"
        )
