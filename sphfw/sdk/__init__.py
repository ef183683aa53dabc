"""The plugin API: everything a plugin package may import from sphfw, from one place.

A plugin (built-in or third-party) imports ``sphfw.sdk`` and its submodules only
(``tests/test_registry.py`` holds it for ``plugins/``); what is not here is sphfw's own and may
change without notice. docs/plugin_authors.md describes each name.

* plugin classes, one per family, and :class:`Parameters` (a plugin's pydantic settings);
* :class:`Family`: the declaration of a family (entry-point group ``sphfw.families``);
* :class:`Term` and :class:`FieldSpec`: a compiled pair or particle function and the fields it
  declares; :class:`SceneContext`: what a plugin knows of the scene (dimension, dx, rho0, ...);
* the particle kinds (:data:`FLUID`, :data:`BOUNDARY`, :data:`OUTSIDE`) and :class:`State`;
* the tuple helpers a pair term computes with (:func:`dot`, :func:`scaled`, ...);
* the names of the wall fields the core keeps (:data:`WALL_VELOCITY_FIELD`, ...);
* the errors a plugin raises (:class:`ConfigError` for a choice it refuses);
* :func:`registered_name`: the name a plugin class is chosen by.

Submodules, imported on demand: ``sphfw.sdk.testing`` (the checks every plugin of a family must
pass) and ``sphfw.sdk.neighbours`` (the search primitives a neighbour-search plugin wraps).
"""
from __future__ import annotations

from ..errors import ConfigError, InstabilityError
from ..families import Family
from ..materials import MaterialEnergy, MaterialEOS
from ..particles import BOUNDARY, FLUID, OUTSIDE, State
from ..plugin import (
    WALL_ACCELERATION_FIELD,
    WALL_VELOCITY_FIELD,
    WALLS_IN_SUMS,
    AbsorptionPlugin,
    BoundaryPlugin,
    DensityDiffusionPlugin,
    DensityPlugin,
    DensityReinitialisationPlugin,
    EnergyPlugin,
    EOSPlugin,
    FieldSpec,
    HeatConductionPlugin,
    InitialConditionPlugin,
    IntegratorPlugin,
    KernelCorrectionPlugin,
    KernelPlugin,
    MetricPlugin,
    NeighbourSearchPlugin,
    NoParameters,
    Parameters,
    Plugin,
    PositionCorrectionPlugin,
    PressureGradientPlugin,
    Requirement,
    RigidPose,
    SceneContext,
    SchemeView,
    SmoothingLengthPlugin,
    TensileCorrectionPlugin,
    Term,
    TimestepPlugin,
    ViscosityPlugin,
    WallLayout,
    WallMotionPlugin,
)
from ..registry import get_registry, registered_name
from ..vector import (
    combined,
    dot,
    outer,
    padded_row,
    pair_matrix_product,
    row,
    scaled,
    solve_small,
)

__all__ = [
    "BOUNDARY", "FLUID", "OUTSIDE", "WALLS_IN_SUMS", "WALL_ACCELERATION_FIELD", "WALL_VELOCITY_FIELD",
    "AbsorptionPlugin", "BoundaryPlugin", "ConfigError", "DensityDiffusionPlugin", "DensityPlugin",
    "DensityReinitialisationPlugin", "EOSPlugin", "EnergyPlugin", "Family", "FieldSpec", "HeatConductionPlugin",
    "InitialConditionPlugin", "InstabilityError", "IntegratorPlugin", "KernelCorrectionPlugin",
    "KernelPlugin", "MaterialEOS", "MaterialEnergy", "MetricPlugin", "NeighbourSearchPlugin", "NoParameters", "Parameters", "Plugin",
    "PositionCorrectionPlugin", "PressureGradientPlugin", "Requirement", "RigidPose", "SceneContext", "SchemeView",
    "SmoothingLengthPlugin", "State", "TensileCorrectionPlugin", "Term", "TimestepPlugin",
    "ViscosityPlugin", "WallLayout", "WallMotionPlugin",
    "combined", "dot", "outer", "padded_row", "pair_matrix_product", "plugin_class", "registered_name", "row",
    "scaled", "solve_small",
]


def plugin_class(family: str, name: str) -> type[Plugin]:
    """The class registered as ``name`` in ``family`` (through its entry point), e.g. for a
    plugin package's own test that sphfw finds it."""
    return get_registry().get(family, name).cls
