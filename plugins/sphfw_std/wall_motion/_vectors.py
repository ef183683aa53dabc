"""A parameter check the translation laws share: their vectors have the scene's dimension."""
from __future__ import annotations

from sphfw.sdk import ConfigError


def check_length(name: str, vector: list[float], dimension: int) -> None:
    """A vector parameter has one component per axis of the scene."""
    if len(vector) != dimension:
        raise ConfigError(f"{name}: needs {dimension} components (scene.dimension = {dimension})")
