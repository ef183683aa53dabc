"""A package outside sphfw declares a new family and two plugins of it, and a config uses both:
plugins/sphfw_example_forces declares ``extra_forces`` (cardinality ``many``) with
``constant_force`` and ``linear_drag``, installed by pip into a temporary folder. Nothing under
``sphfw/`` knows the family: the core resolves it from its declaration, lists it, writes its
schema and compiles its terms into the force pass."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from test_third_party import install, sphfw

import sphfw as sphfw_api
from sphfw.config import apply_overrides
from sphfw.particles import FLUID

PACKAGE = Path(__file__).resolve().parents[1] / "plugins" / "sphfw_example_forces"
ACCELERATION = 2.0
"""|a| of the constant force (m/s^2), downwards."""
DRAG = 4.0
"""k of the linear drag (1/s): the terminal speed is |a| / k = 0.5 m/s, reached to 2 % by t = 1 s (4 / k)."""


@pytest.fixture(scope="module")
def site(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return install(PACKAGE, tmp_path_factory.mktemp("forces"))


def falling_block(forces: object) -> dict:
    """A block of fluid high in a tank without gravity, pushed down by the extra forces: every
    particle gets the same acceleration, so the block falls as one body (no pressure, no shear)
    and stays clear of the floor until t = 1 s (it falls 0.38 m of its 0.6 m gap)."""
    return {
        "scene": {
            "dimension": 2, "dx": 0.05, "gravity": [0.0, 0.0], "hydrostatic_start": False,
            "fluid": [{"box": {"lower": [0.2, 0.8], "upper": [0.6, 1.0]}}],
            "walls": [{"inner": {"lower": [0.0, 0.0], "upper": [0.8, 1.2]}, "layers": 3}],
        },
        "physics": {"eos": {"name": "tait", "c0": 10.0}, "extra_forces": forces},
        "run": {"t_end": 1.0, "progress": False},
        "output": {"every": 0.25},
    }


def write(tmp_path: Path, data: dict) -> Path:
    path = tmp_path / "falling_block.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def test_the_new_family_is_listed_and_in_the_schema(site: Path) -> None:
    listing = sphfw(site, "plugins")
    assert listing.returncode == 0, listing.stderr
    assert "extra_forces: body forces per unit mass added to the momentum equation (any number) (a list: any " \
           "number of them)" in listing.stdout
    assert any(line.split()[:2] == ["constant_force", "[sphfw-example-forces]"] for line in listing.stdout.splitlines())
    schema = sphfw(site, "schema")
    assert '"const": "linear_drag"' in schema.stdout and '"type": "array"' in schema.stdout


def test_a_single_entry_is_a_list_of_one_and_errors_name_the_entry(site: Path, tmp_path: Path) -> None:
    """The spelling of a family before it became ``many`` (one name or mapping) still validates,
    and a bad entry's error names its index."""
    one = sphfw(site, "validate", str(write(tmp_path, falling_block({"name": "linear_drag", "coefficient": 1.0}))))
    assert one.returncode == 0, one.stderr
    assert yaml.safe_load(one.stdout)["physics"]["extra_forces"] == [{"name": "linear_drag", "coefficient": 1.0}]
    bad = sphfw(site, "validate", str(write(tmp_path, falling_block([{"name": "linear_drag", "coefficient": 1.0}, {"name": "constant_force"}]))))
    assert bad.returncode == 2 and "physics.extra_forces.1.acceleration" in bad.stderr, bad.stderr
    assert "Traceback" not in bad.stderr


def test_a_block_falling_under_a_constant_force_and_a_drag_follows_the_analytic_velocity(site: Path,
                                                                                           tmp_path: Path) -> None:
    """dv/dt = -a - k v from rest: v(t) = -(a / k)(1 - exp(-k t)), terminal speed a / k.

    Tolerance 1e-5 m/s: the symplectic scheme's global error on this linear ODE is about
    (k dt)^2 / 12 |v| ~ 2e-6 m/s at the run's dt ~ 1.6e-3 s (1.3e-6 m/s measured); a block missing
    either force is off by 0.1 m/s or more at t = 0.25 s (a alone: 0.5 against 0.32 m/s; k alone: 0).
    Every particle gets the same acceleration, so the block falls as one body."""
    forces = [{"name": "constant_force", "acceleration": [0.0, -ACCELERATION]},
              {"name": "linear_drag", "coefficient": DRAG}]
    out = tmp_path / "run"
    proc = sphfw(site, "run", str(write(tmp_path, falling_block(forces))), "-o", str(out))
    assert proc.returncode == 0, proc.stderr
    snapshots = sphfw_api.open_run(out).snapshots
    fluid = snapshots["kind"].isel(time=0).values == FLUID
    times = snapshots["time"].values
    speeds = snapshots["v"].values[:, fluid, 1].mean(axis=1)
    assert np.ptp(snapshots["v"].values[-1, fluid, 1]) < 1e-6  # the block falls as one body
    expected = -(ACCELERATION / DRAG) * (1.0 - np.exp(-DRAG * times))
    assert times[-1] == pytest.approx(1.0) and len(times) == 5  # t = 0, 0.25, ..., 1
    np.testing.assert_allclose(speeds, expected, rtol=0, atol=1e-5)
    assert abs(speeds[-1]) == pytest.approx(ACCELERATION / DRAG * (1 - math.exp(-DRAG)), abs=1e-5)


def test_an_override_reaches_into_an_entry_given_by_name_alone() -> None:
    """``--set physics.<many family>.<k>.<parameter>=...`` on an entry written as a bare name turns
    it into its mapping, as for a family of cardinality one."""
    data = {"physics": {"extra_forces": ["linear_drag", {"name": "constant_force", "acceleration": [0.0, 1.0]}]}}
    assert apply_overrides(data, ["physics.extra_forces.0.coefficient=2.0"])["physics"]["extra_forces"] == [
        {"name": "linear_drag", "coefficient": 2.0}, {"name": "constant_force", "acceleration": [0.0, 1.0]}]
