"""sphfw: a plugin-style Smoothed Particle Hydrodynamics framework.

The Python API mirrors the command line::

    import sphfw
    cfg = sphfw.load_config("configs/dam_break_2d.yaml", ["run.t_end=0.2"])
    result = sphfw.run(cfg, "out")
    run = sphfw.open_run("out")
    run.diagnostics        # xarray.Dataset over output times
    run.snapshot(-1)       # xarray.Dataset of the last snapshot
"""
from __future__ import annotations

__version__ = "0.1.0"

__all__ = ["RunData", "__version__", "load_config", "open_run", "run"]

_LAZY = {"RunData": "api", "open_run": "api", "run": "api", "load_config": "config"}
"""The API's names and their modules, imported on first use: ``sphfw``'s command line starts
without numba, numpy or the plugins (a Ctrl-C in its first second then meets its own handler)."""


def __getattr__(name: str) -> object:
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
