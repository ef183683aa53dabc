"""Shared fixtures: small scenes built as config dicts, and a helper to run them in-process."""
from __future__ import annotations

import copy
import os
from pathlib import Path
from typing import Any

import pytest
import sphfw_std
import yaml

REPO = Path(__file__).resolve().parents[1]
CONFIGS = REPO / "configs"
DATA = Path(sphfw_std.__file__).resolve().parent / "data"  # shipped with the metrics that use it


def pytest_configure(config: pytest.Config) -> None:
    """Under pytest-xdist, share the cores among the workers: each worker's parallel loops use
    its share of numba's threads, so that two workers on two cores do not contend. (Setting
    NUMBA_NUM_THREADS for the workers' subprocesses is no option: numba re-reads its environment
    when it compiles and refuses a new thread count once its threads run.)"""
    workers = os.environ.get("PYTEST_XDIST_WORKER_COUNT")
    if workers:
        import numba

        numba.set_num_threads(max(1, numba.config.NUMBA_NUM_THREADS // int(workers)))


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """Files holding slow-marked tests run first. ``--dist loadfile`` hands whole files to the
    workers in collection order (``--no-loadscope-reorder``: xdist's default order, most tests
    first, ran the cavity, lock-exchange and Taylor-Green files last, on one worker, while the
    other had run out: 1,232 against 1,158 s of tests, measured), so a long file collected last
    keeps one worker busy after the other is idle; longest first leaves the short files to fill
    the end. The sort is stable: each file keeps its own order."""
    slow = {item.path for item in items if item.get_closest_marker("slow")}
    items.sort(key=lambda item: item.path not in slow)


def load_yaml(path: Path) -> dict[str, Any]:
    return yaml.safe_load(path.read_text())


def small_tank(dx: float = 0.1, depth: float = 0.6, width: float = 0.6, dimension: int = 2, **physics: Any) -> dict[str, Any]:
    """A coarse hydrostatic tank config as a dict (physics sections as given): 2D by default, or
    in 3D a square tank of side ``width`` with gravity along z."""
    across = [width] * (dimension - 1)
    return {
        "scene": {
            "dimension": dimension,
            "dx": dx,
            "gravity": [0.0] * (dimension - 1) + [-9.81],
            "fluid": [{"box": {"lower": [0.0] * dimension, "upper": [*across, depth]}}],
            "walls": [{"inner": {"lower": [0.0] * dimension, "upper": [*across, depth * 1.5]}, "layers": 3}],
        },
        "physics": copy.deepcopy(physics),
        # the property tests built on this tank give its particles random velocities up to the
        # sound speed, and free blobs spread: the weakly compressible checks of run.health
        # (Mach number, density band) would stop them
        "run": {"t_end": 1.0, "progress": False, "health": {"mach": {"action": "off"}, "density": {"action": "off"}}},
        "output": {"every": 1.0},
    }


@pytest.fixture
def write_config(tmp_path: Path):  # type: ignore[no-untyped-def]
    """Write a config dict to a YAML file in tmp_path and return its path."""

    def write(data: dict[str, Any], name: str = "scene.yaml") -> Path:
        path = tmp_path / name
        path.write_text(yaml.safe_dump(data, sort_keys=False))
        return path

    return write
