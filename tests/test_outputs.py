"""A run writes the folder of the public contract; compiled code is reused by a later process."""
from __future__ import annotations

import os
import subprocess
import sys
import xml.etree.ElementTree as ET

import h5py
import numpy as np
import xarray as xr
import yaml
from conftest import small_tank

import sphfw


def test_run_folder_holds_what_the_contract_lists(write_config, tmp_path) -> None:  # type: ignore[no-untyped-def]
    data = small_tank(dx=0.05, depth=0.4, width=0.4)
    data["run"]["t_end"] = 0.02
    data["output"]["every"] = 0.005
    path = write_config(data)
    out = tmp_path / "out"
    proc = subprocess.run([sys.executable, "-m", "sphfw", "run", str(path), "-o", str(out)], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert {p.name for p in out.iterdir()} >= {"config.yaml", "snapshots", "particles.xdmf", "diagnostics.nc", "run.log"}

    resolved = yaml.safe_load((out / "config.yaml").read_text())
    assert resolved["physics"]["eos"]["gamma"] == 7.0  # defaults filled in
    assert sphfw.load_config(out / "config.yaml").data == resolved  # the resolved config runs as is

    snaps = sorted((out / "snapshots").glob("*.h5"))
    assert len(snaps) == 5  # t = 0, 0.005, ..., 0.02
    with h5py.File(snaps[-1]) as fh:
        assert set(fh) >= {"x", "v", "rho", "p", "m", "h", "id", "kind"}
        assert fh["x"].shape[1] == 2 and fh.attrs["dimension"] == 2
        assert fh.attrs["time"] == np.float64(0.02) or abs(fh.attrs["time"] - 0.02) < 1e-12
        n = fh["x"].shape[0]

    tree = ET.parse(out / "particles.xdmf")
    grids = tree.findall(".//Grid[@GridType='Uniform']")
    assert len(grids) == len(snaps)
    for grid in grids:
        for item in grid.iter("DataItem"):
            file, dataset = item.text.split(":")
            with h5py.File(out / file) as fh:
                assert fh[dataset.lstrip("/")].shape[0] == n

    with xr.open_dataset(out / "diagnostics.nc", engine="h5netcdf") as ds:
        assert ds.sizes["time"] == len(snaps)
        assert {"mass", "momentum", "kinetic_energy", "max_speed", "dt", "neighbours_mean", "wall_time"} <= set(ds.data_vars)
        assert np.allclose(ds["mass"], ds["mass"][0], rtol=1e-14)
    assert "finished" in (out / "run.log").read_text()


def test_earlier_run_in_the_same_folder_is_kept(write_config, tmp_path) -> None:  # type: ignore[no-untyped-def]
    data = small_tank(dx=0.1)
    data["run"]["max_steps"] = 3
    cfg = sphfw.load_config(write_config(data))
    out = tmp_path / "out"
    sphfw.run(cfg, out)
    sphfw.run(cfg, out)
    assert (tmp_path / "out.previous-1" / "config.yaml").exists()
    assert (out / "config.yaml").exists()


CACHE_PROBE = """
import sys
import sphfw
from sphfw.simulation import Simulation
sim = Simulation.from_config(sphfw.load_config(sys.argv[1]))
mod = sim.evaluate.scheme.module
names = [plan.name for plan in sim.evaluate.scheme.source.passes]
print(sum(len(getattr(mod, name).stats.cache_misses) for name in names),
      sum(sum(getattr(mod, name).stats.cache_hits.values()) for name in names))
"""


def test_second_process_loads_compiled_passes_from_the_cache(write_config, tmp_path) -> None:  # type: ignore[no-untyped-def]
    env = dict(os.environ, SPHFW_CACHE_DIR=str(tmp_path / "cache"))
    path = write_config(small_tank(dx=0.1, kernel="wendland_c2", eos="linear"))

    def probe() -> tuple[int, int]:
        proc = subprocess.run([sys.executable, "-c", CACHE_PROBE, str(path)], capture_output=True, text=True, env=env)
        assert proc.returncode == 0, proc.stderr
        misses, hits = proc.stdout.split()
        return int(misses), int(hits)

    assert probe() == (2, 0)  # first process compiles
    assert probe() == (0, 2)  # the second compiles nothing
    # A parameter change is a run-time argument: still nothing to compile.
    data = small_tank(dx=0.1, kernel="wendland_c2", eos={"name": "linear", "c0": 77.0})
    path.write_text(yaml.safe_dump(data))
    assert probe() == (0, 2)


def test_api_open_run(write_config, tmp_path) -> None:  # type: ignore[no-untyped-def]
    data = small_tank(dx=0.1)
    data["run"]["t_end"] = 0.01
    data["output"]["every"] = 0.005
    result = sphfw.run(write_config(data), tmp_path / "api")
    run = sphfw.open_run(result.outdir)
    assert run.diagnostics.sizes["time"] == 3
    snap = run.snapshot(-1)
    assert snap["x"].shape == (result.particles, 2)
    assert np.allclose(run.times, [0.0, 0.005, 0.01])
    every = run.snapshots  # all snapshots as one lazy dataset over time
    assert every["x"].shape == (3, result.particles, 2) and np.allclose(every["time"], run.times)
    for k in range(3):
        assert np.array_equal(every["p"].isel(time=k).values, run.snapshot(k)["p"].values)
    assert np.array_equal(every["v"][:, 7, 1].values, [run.snapshot(k)["v"].values[7, 1] for k in range(3)])
