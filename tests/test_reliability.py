"""Reliability and security (issue 12): untrusted configs import nothing and stay small, a full
or read-only disk ends the run cleanly with the earlier output intact, every run records the
versions it ran with, and an earlier run is replaced only on request."""
from __future__ import annotations

import errno
import json
import os
from pathlib import Path

import h5py
import pytest
import xarray as xr
import yaml
from click.testing import Result
from conftest import small_tank
from helpers import FailingWrites, cli_runner

import sphfw.io
from sphfw.cli import main
from sphfw.config import MAX_CONFIG_DEPTH, MAX_CONFIG_NODES, load_config
from sphfw.errors import ConfigError


def sphfw_cli(*args: str) -> Result:
    return cli_runner().invoke(main, list(args))


def write(path: Path, data: dict) -> Path:
    path.write_text(yaml.safe_dump(data))
    return path


def tiny_tank(tmp_path: Path, **run: object) -> Path:
    data = small_tank(dx=0.1)
    data["run"].update({"t_end": 0.02, "progress": False, **run})
    data["output"]["every"] = 0.005
    return write(tmp_path / "tank.yaml", data)


MARKER_MODULE = '''
import pathlib
pathlib.Path(__file__).with_suffix(".imported").write_text("imported")

class Kernel:
    pass
'''


def test_an_import_path_in_a_config_is_refused_without_importing_it(tmp_path: Path,
                                                                     monkeypatch: pytest.MonkeyPatch) -> None:
    (tmp_path / "sphfw_marker_module.py").write_text(MARKER_MODULE)
    monkeypatch.syspath_prepend(str(tmp_path))
    for name in ("sphfw_marker_module:Kernel", "os:system"):
        config = write(tmp_path / "bad.yaml", small_tank(kernel=name))
        result = sphfw_cli("validate", str(config))
        assert result.exit_code == 2, result.output
        assert f"physics.kernel.name: {name!r} is an import path" in result.stderr and "--allow-import" in result.stderr
    assert not (tmp_path / "sphfw_marker_module.imported").exists()
    # with --allow-import the module is imported, and still has to be a plugin of the family
    result = sphfw_cli("validate", "--allow-import", str(tmp_path / "bad.yaml"))  # os:system, written last
    assert result.exit_code == 2 and "'os:system' is not a sphfw kernel plugin class" in result.stderr
    trusted = write(tmp_path / "trusted.yaml", small_tank(kernel="sphfw_std.kernel.wendland_c2:WendlandC2"))
    assert sphfw_cli("validate", str(trusted)).exit_code == 2
    assert sphfw_cli("validate", "--allow-import", str(trusted)).exit_code == 0


@pytest.mark.parametrize("text", [
    # a "billion laughs": 9 levels of 10 aliases each, 10^9 values once expanded, a few hundred bytes here
    "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n" + "".join(
        f"a{k}: &a{k} [{', '.join([f'*a{k - 1}'] * 10)}]\n" for k in range(1, 10)),
    "scene: " + "[" * 5000 + "]" * 5000 + "\n",
    "scene: " + "{a: " * (MAX_CONFIG_DEPTH + 1) + "1" + "}" * (MAX_CONFIG_DEPTH + 1) + "\n",
], ids=["aliases", "deep-lists", "deep-mappings"])
def test_oversized_yaml_is_refused_quickly(tmp_path: Path, text: str) -> None:
    path = tmp_path / "big.yaml"
    path.write_text(text)
    result = sphfw_cli("validate", str(path))
    assert result.exit_code == 2, result.output
    assert f"more than {MAX_CONFIG_NODES} values" in result.stderr or "nested deeper than" in result.stderr


def test_a_config_file_over_the_size_limit_is_not_read(tmp_path: Path) -> None:
    path = tmp_path / "huge.yaml"
    path.write_text("# padding\n" * 200_000)
    result = sphfw_cli("validate", str(path))
    assert result.exit_code == 2 and "larger than 1 MiB" in result.stderr


@pytest.mark.parametrize("folder", ["/tmp/sphfw-elsewhere", "../outside", "runs/../../outside"])
def test_a_config_cannot_send_its_output_outside_the_working_folder(tmp_path: Path, folder: str) -> None:
    data = small_tank()
    data["output"]["dir"] = folder
    with pytest.raises(ConfigError, match=r"output.dir: .*relative path without '\.\.'"):
        load_config(write(tmp_path / "out.yaml", data))


@pytest.mark.parametrize("error", [errno.ENOSPC, errno.EROFS])
def test_a_full_or_read_only_disk_ends_the_run_with_exit_1_and_keeps_what_was_written(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch, error: int) -> None:
    monkeypatch.setattr(sphfw.io, "open", FailingWrites(error, ".snap_", fail_at=3), raising=False)
    outdir = tmp_path / "run"
    result = sphfw_cli("run", str(tiny_tank(tmp_path)), "-o", str(outdir))
    assert result.exit_code == 1, result.output
    message = result.stderr.strip()
    assert message.startswith(f"sphfw: error: cannot write {outdir / 'snapshots' / 'snap_00002.h5'}: ")
    assert f": {os.strerror(error)}; the 2 snapshots written before (to t = 0.005 s) are intact" in message
    assert "Traceback" not in message
    monkeypatch.undo()
    kept = sorted(p.name for p in (outdir / "snapshots").iterdir())
    assert kept == ["snap_00000.h5", "snap_00001.h5"]  # no temporary file left behind
    for name in kept:
        with h5py.File(outdir / "snapshots" / name) as fh:
            assert fh["x"].shape[0] > 0
    with xr.open_dataset(outdir / "diagnostics.nc") as ds:
        assert ds.sizes["time"] == 2


def test_each_run_records_the_versions_it_ran_with(tmp_path: Path) -> None:
    outdir = tmp_path / "run"
    assert sphfw_cli("run", str(tiny_tank(tmp_path, max_steps=2)), "-o", str(outdir)).exit_code == 0
    with xr.open_dataset(outdir / "diagnostics.nc") as ds:
        versions = json.loads(ds.attrs["versions"])
    import numba
    import numpy
    import pydantic

    assert versions["numpy"] == numpy.__version__ and versions["numba"] == numba.__version__
    assert versions["pydantic"] == pydantic.VERSION and versions["sphfw"] == sphfw.__version__
    assert {"python", "h5py", "xarray", "llvmlite"} <= set(versions)
    assert "versions: python " in (outdir / "run.log").read_text()


def test_an_earlier_run_is_replaced_only_with_overwrite(tmp_path: Path) -> None:
    config, outdir = tiny_tank(tmp_path, max_steps=2), tmp_path / "run"
    for _ in range(2):
        assert sphfw_cli("run", str(config), "-o", str(outdir)).exit_code == 0
    assert (tmp_path / "run.previous-1" / "diagnostics.nc").exists()
    assert sphfw_cli("run", str(config), "-o", str(outdir), "--overwrite").exit_code == 0
    assert not (tmp_path / "run.previous-2").exists() and (outdir / "diagnostics.nc").exists()
    (tmp_path / "notes").mkdir()
    (tmp_path / "notes" / "mine.txt").write_text("not a run")
    refused = sphfw_cli("run", str(config), "-o", str(tmp_path / "notes"), "--overwrite")
    assert refused.exit_code == 2 and (tmp_path / "notes" / "mine.txt").exists()
