"""``sphfw study``: axes over dotted keys, points in worker processes, a dataset that resumes."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numba
import numpy as np
import pytest
import xarray as xr
import yaml
from conftest import CONFIGS

from sphfw.errors import ConfigError
from sphfw.study import (
    load_study,
    map_markdown,
    pareto_front,
    points,
    report,
    run_study,
    stability_map,
)

STUDY = {
    "base": str(CONFIGS / "hydrostatic_tank_2d.yaml"),
    "set": ["scene.dx=0.1", "run.max_steps=30", "run.t_end=10.0", "output.every=10.0"],
    # four values of a numeric parameter (one compiled scheme for all) times two of the dt
    # collapse threshold: 0.99999 of the first dt is crossed as soon as the fluid starts moving,
    # so those points stop as unstable
    "axes": {"physics.viscosity.alpha": [0.05, 0.1, 0.2, 0.4], "run.min_dt_fraction": [0.001, 0.99999]},
    "metrics": ["mass_change"],
}


def read(path: Path) -> xr.Dataset:
    with xr.open_dataset(path, engine="h5netcdf") as data:
        return data.load()


def sphfw_study(path: Path, outdir: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "sphfw", "study", str(path), "-o", str(outdir), "--workers", "2"],
                          capture_output=True, text=True, check=False)


@pytest.mark.slow
def test_a_study_runs_its_points_records_failures_and_resumes(tmp_path: Path) -> None:
    path = tmp_path / "study.yaml"
    path.write_text(yaml.safe_dump(STUDY, sort_keys=False))
    outdir = tmp_path / "out"
    first = sphfw_study(path, outdir)
    assert first.returncode == 0, first.stderr
    assert "8 of 8 points to run, 2 at a time" in first.stderr
    data = read(outdir / "study.nc")
    assert dict(data.sizes) == {"physics.viscosity.alpha": 4, "run.min_dt_fraction": 2, "repeat": 1}
    np.testing.assert_allclose(data["physics.viscosity.alpha"].values, [0.05, 0.1, 0.2, 0.4])
    status = data["status"].values[..., 0]
    assert (status[:, 0] == "ok").all() and (status[:, 1] == "unstable").all(), status
    assert all("dt" in m for m in data["message"].values[:, 1, 0])
    assert (data["steps"].values[:, 0, 0] == 30).all()
    assert (data["particle_steps_per_second"].values[:, 0, 0] > 0).all()
    assert (data["threads"].values[:, 0, 0] == max(1, numba.config.NUMBA_NUM_THREADS // 2)).all()  # a share each
    assert (data["mass_change"].values[:, 0, 0] == 0.0).all()  # fixed particle masses, none left the tank
    # a process of its own per point: numpy, numba and the compiled scheme take well over 50 MiB,
    # and no point carries another's
    peak = data["peak_memory_mb"].values  # recorded for the unstable points too
    assert (peak > 50).all() and (peak < 4096).all(), peak
    # a killed study: three points never recorded
    missing = data.copy(deep=True)
    missing["status"][:3, 0, 0] = ""
    missing.to_netcdf(outdir / "study.nc", engine="h5netcdf")
    second = sphfw_study(path, outdir)
    assert second.returncode == 0, second.stderr
    assert "3 of 8 points to run" in second.stderr
    assert len(list(outdir.glob("*.previous-*"))) == 3  # only those ran again (their first runs kept)
    again = read(outdir / "study.nc")
    assert (again["status"].values == data["status"].values).all()
    figure, table = report(outdir)
    assert figure.stat().st_size > 0
    assert table.read_text().count("\n| 0.") == 4  # the four ok points, unstable ones left out
    mapped = subprocess.run([sys.executable, "-m", "sphfw", "study", str(path), "-o", str(outdir), "--map",
                             "run.min_dt_fraction"], capture_output=True, text=True, check=False)
    assert mapped.returncode == 0, mapped.stderr
    rows = (outdir / "stability.md").read_text().splitlines()[2:]
    assert rows == [f"| {alpha:g} | 0.001 | 0.99999 | time step |" for alpha in (0.05, 0.1, 0.2, 0.4)], rows
    assert (outdir / "stability.png").stat().st_size > 0


def test_zipped_axes_step_together_and_a_bad_study_names_its_key(tmp_path: Path) -> None:
    path = tmp_path / "zip.yaml"
    path.write_text(yaml.safe_dump({**STUDY, "combine": "zip", "axes": {"scene.dx": [0.1, 0.05], "run.t_end": [1, 2]}}, sort_keys=False))
    assert [p.overrides[-2:] for p in points(load_study(path))] == [
        ("scene.dx=0.1", "run.t_end=1"), ("scene.dx=0.05", "run.t_end=2")]
    path.write_text(yaml.safe_dump({**STUDY, "combine": "zip", "axes": {"scene.dx": [0.1, 0.05], "run.t_end": [1]}}, sort_keys=False))
    with pytest.raises(ConfigError, match="zip needs axes of one length"):
        load_study(path)
    # an axis named without a dot sets several keys together
    resolution = [{"scene.dx": 0.1, "run.t_end": 1}, {"scene.dx": 0.05, "run.t_end": 2}]
    path.write_text(yaml.safe_dump({**STUDY, "axes": {"resolution": resolution, "physics.viscosity.alpha": [0.1, 0.2]}},
                                   sort_keys=False))
    assert [p.overrides[len(STUDY["set"]):] for p in points(load_study(path))] == [
        ("scene.dx=0.1", "run.t_end=1", "physics.viscosity.alpha=0.1"), ("scene.dx=0.1", "run.t_end=1", "physics.viscosity.alpha=0.2"),
        ("scene.dx=0.05", "run.t_end=2", "physics.viscosity.alpha=0.1"), ("scene.dx=0.05", "run.t_end=2", "physics.viscosity.alpha=0.2")]
    path.write_text(yaml.safe_dump({**STUDY, "axes": {"resolution": [0.1, 0.05]}}, sort_keys=False))
    with pytest.raises(ConfigError, match="axes.resolution.0: an axis named without a dot takes mappings"):
        load_study(path)
    two = [{"name": "mass_change"}, {"name": "mass_change"}]
    path.write_text(yaml.safe_dump({**STUDY, "metrics": two}, sort_keys=False))
    with pytest.raises(ConfigError, match="metrics.1: 'mass_change' is recorded already; give this one a label"):
        load_study(path)
    path.write_text(yaml.safe_dump({**STUDY, "metrics": [two[0], {**two[1], "label": "again"}]}, sort_keys=False))
    assert list(load_study(path).metric_sections("study")) == ["mass_change", "again"]
    path.write_text(yaml.safe_dump({**STUDY, "repeat": 2}, sort_keys=False))
    with pytest.raises(ConfigError, match="repeat"):
        load_study(path)
    path.write_text(yaml.safe_dump({**STUDY, "metrics": ["mass_change", "no_such_metric"]}, sort_keys=False))
    with pytest.raises(ConfigError, match=r"metrics.1.name: unknown metric plugin 'no_such_metric'"):
        load_study(path)


def test_a_numeric_axis_compiles_once(tmp_path: Path) -> None:
    """Issue 8, acceptance 5: a sweep over the artificial viscosity's alpha, from an empty
    compiled-code cache, compiles at the first point only; the others load the cached scheme."""
    path = tmp_path / "alpha.yaml"
    path.write_text(yaml.safe_dump({**STUDY, "axes": {"physics.viscosity.alpha": [0.05, 0.1, 0.2]}}, sort_keys=False))
    environment = {**os.environ, "SPHFW_CACHE_DIR": str(tmp_path / "cache")}
    done = subprocess.run([sys.executable, "-m", "sphfw", "study", str(path), "-o", str(tmp_path / "out"), "--workers", "1"],
                          capture_output=True, text=True, env=environment, check=False)
    assert done.returncode == 0, done.stderr
    compile_seconds = read(tmp_path / "out" / "study.nc")["compile_seconds"].values.ravel()
    # measured 2.35 s for the first (the scheme's fused passes compiled; the core's own numba
    # functions come from their cache) and 0.03-0.04 s for the others (the cached passes loaded,
    # the particles built); a point that recompiled would take as long as the first
    assert compile_seconds[1:].max() < 0.25 * compile_seconds[0], compile_seconds


def test_the_pareto_front_keeps_the_points_nothing_beats_on_cost_and_error() -> None:
    cost = np.array([1.0, 2.0, 3.0, 4.0, 2.5])
    error = np.array([0.5, 0.2, 0.3, 0.05, 0.2])
    np.testing.assert_array_equal(pareto_front(cost, error), [True, True, False, True, False])


def test_a_study_on_a_dask_cluster_gives_the_local_results(tmp_path: Path) -> None:
    distributed = pytest.importorskip("distributed")
    path = tmp_path / "study.yaml"
    path.write_text(yaml.safe_dump({**STUDY, "axes": {"physics.viscosity.alpha": [0.05, 0.2]}}, sort_keys=False))
    local = run_study(path, tmp_path / "local", workers=2, echo=lambda line: None)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster:
        remote = run_study(path, tmp_path / "dask", echo=lambda line: None,
                           scheduler="dask://" + cluster.scheduler_address.removeprefix("tcp://"))
    assert (remote["status"].values == "ok").all()
    for name in ("steps", "end_time", "mass_change"):  # end_time sums the 30 adaptive steps: the same bits
        np.testing.assert_array_equal(remote[name].values, local[name].values, err_msg=name)


def test_the_stability_map_finds_where_each_row_stops_being_stable() -> None:
    """Four rows along a Courant-number axis: stable up to 0.4, stable throughout, unstable from
    the start, and unstable at 0.2 but ok again at 0.8 (a limit that is not a sharp threshold).
    The axis is given out of order, and a repeat that failed makes its point unstable."""
    cfl = [0.8, 0.1, 0.2, 0.4]
    ok = {"edge": [0, 1, 1, 1], "always": [1, 1, 1, 1], "never": [0, 0, 0, 0], "again": [1, 1, 0, 0]}
    status = np.array([[["ok" if good else "unstable"] * 2 for good in line] for line in ok.values()], dtype=object)
    message = np.where(status == "ok", "", "check 'mach' failed at step 3, t = 0.1 s: Mach number 0.6 above 0.5")
    data = xr.Dataset({"status": (("scheme", "cfl", "repeat"), status.astype(str)),
                       "message": (("scheme", "cfl", "repeat"), message.astype(str))},
                      coords={"scheme": list(ok), "cfl": cfl, "repeat": [0, 1]})
    table = stability_map(data, "cfl")
    rows = {row["scheme"]: row for row in table.to_dict("records")}
    assert (rows["edge"]["largest_stable"], rows["edge"]["first_unstable"]) == (0.4, 0.8)
    assert rows["edge"]["stopped_by"] == "mach" and not rows["edge"]["stable_again"]
    assert rows["always"]["largest_stable"] == 0.8 and np.isnan(rows["always"]["first_unstable"])
    assert np.isnan(rows["never"]["largest_stable"]) and rows["never"]["first_unstable"] == 0.1
    assert (rows["again"]["largest_stable"], rows["again"]["first_unstable"]) == (0.1, 0.2)
    assert rows["again"]["stable_again"]
    data["status"][1, 2, 1] = "failed"  # "always" at 0.2: one repeat of two failed
    assert stability_map(data, "cfl").to_dict("records")[1]["first_unstable"] == 0.2
    assert "| again | 0.1 | 0.2 (ok again above) | mach |" in map_markdown(table)
    with pytest.raises(ConfigError, match="no numeric axis 'scheme'.*numeric axes: cfl"):
        stability_map(data, "scheme")
