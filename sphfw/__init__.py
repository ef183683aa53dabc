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

from .api import RunData, open_run, run  # noqa: E402
from .config import load_config  # noqa: E402

__all__ = ["RunData", "__version__", "load_config", "open_run", "run"]
