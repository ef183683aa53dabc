"""Probes (issue 11): fields sampled during the run by Shepard-normalised kernel interpolation.

The run's samples are checked against an interpolation done afterwards from the snapshots by a
separate implementation here (brute-force distances and the cubic spline of the review, eq 8,
written out again), so a wrong neighbour search, kernel, volume or normalisation in the run's
sampler shows as a difference far above round-off.
"""
from __future__ import annotations

from pathlib import Path

import h5py
import numpy as np
import pytest
import xarray as xr

from sphfw.config import load_config
from sphfw.errors import ConfigError
from sphfw.probes import Probes
from sphfw.runner import run

CONFIG = Path(__file__).parents[1] / "configs" / "dam_break_2d.yaml"
WALL_PROBE = [4.0, 0.2]
"""On the face of the tank's right wall, 0.2 m up, where the front hits."""
COARSE = ["scene.dx=0.1", "run.progress=false"]  # 518 particles, cubic spline h = 0.13 m


def cubic_spline_2d(r: np.ndarray, h: np.ndarray) -> np.ndarray:
    """The review's eq 8 in 2D: C/h^2 (1 - 1.5 q^2 + 0.75 q^3) for q < 1, C/h^2 0.25 (2 - q)^3 for
    1 <= q < 2, C = 10 / (7 pi)."""
    q = r / h
    inner = 1 - 1.5 * q**2 + 0.75 * q**3
    outer = 0.25 * (2 - q) ** 3
    return 10 / (7 * np.pi) / h**2 * np.where(q < 1, inner, np.where(q < 2, outer, 0.0))


def offline_shepard(snapshot: Path, point: list[float], field: str, walls: bool = True) -> float:
    """sum_j f_j V_j W / sum_j V_j W over fluid and (unless ``walls`` is false) wall particles
    (dynamic walls take part in the sums); NaN where no counted particle is in reach."""
    with h5py.File(snapshot) as fh:
        x, h, m, rho, kind, values = (fh[k][()] for k in ("x", "h", "m", "rho", "kind", field))
    counted = kind != 2 if walls else kind == 0
    weight = m / rho * cubic_spline_2d(np.linalg.norm(x - np.asarray(point), axis=1), h) * counted
    return float((weight * values).sum() / weight.sum()) if weight.sum() > 0 else float("nan")


@pytest.fixture(scope="module")
def dam_break(tmp_path_factory: pytest.TempPathFactory) -> Path:
    outdir = tmp_path_factory.mktemp("probes") / "run"
    cfg = load_config(CONFIG, [*COARSE, "run.t_end=1.0", "output.every=0.05",
                               (f"output.probes={{wall: {{point: {WALL_PROBE}}}, "
                                f"fluid: {{point: {WALL_PROBE}, include_walls: false}}}}")])
    run(cfg, outdir)
    return outdir


def test_wall_pressure_probe_matches_the_snapshots_interpolated_offline(dam_break: Path) -> None:
    with xr.open_dataset(dam_break / "diagnostics.nc") as ds:
        sampled = ds["probe_wall_p"].values
        probe_times = ds["probe_time"].values
        snapshot_times = ds["time"].values
    snapshots = sorted((dam_break / "snapshots").glob("snap_*.h5"))
    np.testing.assert_array_equal(probe_times, snapshot_times)  # probe_every defaults to output.every
    offline = np.array([offline_shepard(path, WALL_PROBE, "p") for path in snapshots])
    # the same sum in another order: equal to round-off relative to the largest pressure
    np.testing.assert_allclose(sampled, offline, rtol=1e-9, atol=1e-9 * np.abs(offline).max())
    # and it reads what happens there: ambient pressure on the dry wall until the front arrives
    # (at about 0.75 s at this resolution), then the impact, more than the column's rho0 g H
    rho_g_h = 1000.0 * 9.81 * 2.0
    assert np.abs(sampled[probe_times < 0.7]).max() < 0.01 * rho_g_h
    assert sampled[probe_times > 0.7].max() > rho_g_h


def test_a_fluid_only_probe_samples_nan_until_the_fluid_arrives(dam_break: Path) -> None:
    """Walls left out, the probe on the dry wall has no neighbour until the front reaches it: NaN
    then (not a failed run), and afterwards the fluid-only interpolation of the snapshots."""
    with xr.open_dataset(dam_break / "diagnostics.nc") as ds:
        sampled = ds["probe_fluid_p"].values
    snapshots = sorted((dam_break / "snapshots").glob("snap_*.h5"))
    offline = np.array([offline_shepard(path, WALL_PROBE, "p", walls=False) for path in snapshots])
    assert np.isnan(sampled[0]) and np.isfinite(sampled[-1])
    np.testing.assert_array_equal(np.isnan(sampled), np.isnan(offline))
    wet = np.isfinite(offline)
    np.testing.assert_allclose(sampled[wet], offline[wet], rtol=1e-9, atol=1e-9 * np.abs(offline[wet]).max())


def test_line_probe_reads_the_hydrostatic_column(tmp_path: Path) -> None:
    """At t = 0 the column starts hydrostatic, p = rho0 g (H - y) at every particle. Kernel
    interpolation on the lattice reproduces a linear field wherever the support is full (the
    lattice is symmetric about each point there), so a line through the column reads it to
    0.1 % of the bottom pressure. The line stops short of the free surface by more than the
    support (0.26 m), where the neighbourhood is cut off and the normalised sum is not linear."""
    line = "{column: {line: {start: [0.5, 0.3], end: [0.5, 1.7], points: 8}, fields: [p, v]}}"
    cfg = load_config(CONFIG, [*COARSE, "run.max_steps=1", f"output.probes={line}"])
    run(cfg, tmp_path / "run")
    with xr.open_dataset(tmp_path / "run" / "diagnostics.nc") as ds:
        p = ds["probe_column_p"].isel(probe_time=0).values
        y = ds["probe_column_position"].values[:, 1]
        v = ds["probe_column_v"].isel(probe_time=0).values
    exact = 1000.0 * 9.81 * (2.0 - y)
    assert np.abs(p - exact).max() < 1e-3 * 1000.0 * 9.81 * 2.0
    assert v.shape == (8, 2) and np.all(v == 0.0)


def test_probe_configuration_errors() -> None:
    both = "output.probes={a: {point: [1.0, 1.0], line: {start: [0, 0], end: [1, 1]}}}"
    with pytest.raises(ConfigError, match="output.probes.a: give exactly one of point and line"):
        load_config(CONFIG, [both])
    with pytest.raises(ConfigError, match=r"output.probes.a.point: needs 2 coordinates"):
        load_config(CONFIG, ["output.probes={a: {point: [1.0]}}"])
    with pytest.raises(ConfigError, match=r"output.probes.a.fields: \['q'\] are not fields of this scheme"):
        load_config(CONFIG, [*COARSE, "output.probes={a: {point: [1.0, 1.0], fields: [p, q]}}"])  # as validate does


def test_walls_enter_the_interpolation_only_where_they_take_part_in_the_sums() -> None:
    probe = "output.probes={a: {point: [1.0, 1.0]}, b: {point: [1.0, 1.0], include_walls: true}}"
    for boundary, default in (("dynamic_particles", True), ("monaghan_repulsive", False)):
        cfg = load_config(CONFIG, [probe, f"physics.boundary={boundary}"])
        probes = Probes.of(cfg.output, cfg.plugins["boundary"], {"x": np.zeros((1, 2)), "p": np.zeros(1)}, cfg.source)
        assert probes.include_walls == {"a": default, "b": True}


def test_a_probe_within_the_support_of_a_wall_warns(dam_break: Path) -> None:
    text = (dam_break / "run.log").read_text()
    assert "output.probes.wall: 1 of its 1 points lie closer than the kernel support" in text
