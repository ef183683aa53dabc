"""The requirement shared by plugins that work on an evolved density (a helper module, not a plugin)."""
from __future__ import annotations

from sphfw.sdk import Requirement


def evolved_density(why: str) -> Requirement:
    """rho evolved through a rate (continuity density); ``why`` says what the plugin does with it."""
    return Requirement("evolved", "rho", family="density", why=why, suggestion="continuity")
