"""Trustworthy runs (issue 35): no data loss, no crash on a full disk, no trusted garbage, honest
messages and exit codes. Each test reproduces a failure seen on d678996 (named in its docstring)."""
from __future__ import annotations

import errno
import os
import shlex
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import h5py
import numpy as np
import pytest
import yaml
from click.testing import Result
from conftest import CONFIGS, small_tank
from helpers import FailingWrites, cli_runner

import sphfw.io
from sphfw.cli import main
from sphfw.config import MAX_CONFIG_NODES, safe_yaml
from sphfw.errors import ConfigError
from sphfw.runner import RUN_MARKER


def sphfw_cli(*args: str, env: dict[str, str] | None = None) -> Result:
    return cli_runner().invoke(main, list(args), env=env)


PARTICLES = 126
"""Of conftest's small tank at dx = 0.1 m."""


def tiny_tank(folder: Path, name: str = "tank.yaml", dx: float = 0.1, **run: object) -> Path:
    """126 particles (at dx = 0.1 m) for 20 steps: a run folder in well under a second once compiled."""
    data = small_tank(dx=dx)
    data["run"].update({"t_end": 1.0, "max_steps": 20, "progress": False, **run})
    data["output"]["every"] = 0.005
    path = folder / name
    path.write_text(yaml.safe_dump(data))
    return path


# --- 1. --overwrite deletes only what sphfw wrote -------------------------------------------------

def test_overwrite_never_deletes_a_folder_that_merely_holds_a_config_yaml(tmp_path: Path) -> None:
    """d678996: `--overwrite` removed a project folder holding a config.yaml and a thesis."""
    project = tmp_path / "project"
    project.mkdir()
    (project / "config.yaml").write_text("scene: {}\n")
    (project / "thesis.tex").write_text("years of work")
    result = sphfw_cli("run", str(tiny_tank(tmp_path)), "-o", str(project), "--overwrite")
    assert result.exit_code == 2, result.output
    assert f"no {RUN_MARKER} file" in result.stderr
    assert sorted(p.name for p in project.iterdir()) == ["config.yaml", "thesis.tex"]


def test_overwrite_in_the_working_directory_keeps_everything_sphfw_did_not_write(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """d678996: `-o . --overwrite` emptied the working directory, the config being run included."""
    monkeypatch.chdir(tmp_path)
    config = tiny_tank(tmp_path)
    refused = sphfw_cli("run", str(config), "-o", ".", "--overwrite")
    assert refused.exit_code == 2 and config.exists()
    # a run folder (with the marker) that a user added files to, run again with --overwrite
    run_dir = tmp_path / "run"
    assert sphfw_cli("run", str(config), "-o", str(run_dir)).exit_code == 0
    (run_dir / "notes.md").write_text("mine")
    (run_dir / "snapshots" / "figure.png").write_bytes(b"mine too")
    monkeypatch.chdir(run_dir)
    assert sphfw_cli("run", str(config), "-o", ".", "--overwrite").exit_code == 0
    assert (run_dir / "notes.md").read_text() == "mine" and (run_dir / "snapshots" / "figure.png").exists()
    assert (run_dir / RUN_MARKER).exists() and (run_dir / "diagnostics.nc").exists()
    # without --overwrite the earlier run would have to be renamed, and the working directory cannot be
    kept = sphfw_cli("run", str(config), "-o", ".")
    assert kept.exit_code == 2 and "working directory" in kept.stderr
    assert (run_dir / "notes.md").exists()


def test_overwrite_refuses_to_delete_the_config_being_run(tmp_path: Path) -> None:
    run_dir = tmp_path / "run"
    assert sphfw_cli("run", str(tiny_tank(tmp_path)), "-o", str(run_dir)).exit_code == 0
    again = sphfw_cli("run", str(run_dir / "config.yaml"), "-o", str(run_dir), "--overwrite")
    assert again.exit_code == 2 and "holds the config being run" in again.stderr
    assert (run_dir / "config.yaml").exists() and (run_dir / "diagnostics.nc").exists()


def test_without_overwrite_an_earlier_run_is_kept_and_a_foreign_folder_refused(tmp_path: Path) -> None:
    config, run_dir = tiny_tank(tmp_path), tmp_path / "run"
    for _ in range(2):
        assert sphfw_cli("run", str(config), "-o", str(run_dir)).exit_code == 0
    assert (tmp_path / "run.previous-1" / RUN_MARKER).exists()
    foreign = tmp_path / "foreign"
    foreign.mkdir()
    (foreign / "config.yaml").write_text("not sphfw's")
    (foreign / "diagnostics.nc").write_text("not sphfw's either")
    result = sphfw_cli("run", str(config), "-o", str(foreign))
    assert result.exit_code == 2 and not (tmp_path / "foreign.previous-1").exists()
    assert (foreign / "config.yaml").read_text() == "not sphfw's"


# --- 2. a full disk ends the run with one line ------------------------------------------------------

def errors(stderr: str) -> list[str]:
    """The lines of a run's stderr that are not a health check's first warning."""
    return [line for line in stderr.strip().splitlines() if not line.startswith("sphfw: warning: check")]


def assert_failed_cleanly(result: Result, outdir: Path, snapshots: int) -> None:
    assert result.exit_code == 1, result.output
    lines = errors(result.stderr)
    assert len(lines) == 1 and "Traceback" not in result.output, result.stderr
    assert "No space left on device" in lines[0] and "intact" in lines[0] and "free space" in lines[0]
    assert not list(outdir.rglob(".*.tmp")), "a temporary file was left behind"
    kept = sorted((outdir / "snapshots").glob("snap_*.h5"))
    assert len(kept) == snapshots
    for path in kept:
        with h5py.File(path) as fh:
            assert fh["x"].shape == (PARTICLES, 2) and np.isfinite(fh["x"][()]).all()


@pytest.mark.parametrize(("part", "kept"), [(".snap_00002", 2), (".diagnostics.nc", 3)])
def test_a_failed_write_ends_the_run_with_one_line_and_no_temporary_file(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch, part: str, kept: int) -> None:
    """d678996: after the first failed write, the diagnostics rewrite in the run loop's finally
    crashed the process (exit 139) with h5py tracebacks and left a .diagnostics.nc*.tmp."""
    monkeypatch.setattr(sphfw.io, "open", FailingWrites(errno.ENOSPC, part, fail_at=1 if "snap" in part else 3),
                        raising=False)
    outdir = tmp_path / "run"
    result = sphfw_cli("run", str(tiny_tank(tmp_path)), "-o", str(outdir))
    monkeypatch.undo()
    assert_failed_cleanly(result, outdir, snapshots=kept)


def _mount_tmpfs(folder: Path, size: str) -> bool:
    folder.mkdir()
    return shutil.which("mount") is not None and os.geteuid() == 0 and subprocess.run(
        ["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(folder)], capture_output=True,
        check=False).returncode == 0


@pytest.mark.parametrize("size", ["120k", "200k"])
def test_a_real_full_disk_ends_the_run_with_one_line(tmp_path: Path, size: str) -> None:
    """d678996 crashed with exit 139 on tmpfs of 120 and 200 kB (the tank's snapshots are 33 kB)."""
    disk = tmp_path / "disk"
    if not _mount_tmpfs(disk, size):
        pytest.skip("mounting a tmpfs needs root")
    try:
        config = tiny_tank(tmp_path, dx=0.05, max_steps=None, t_end=0.5)
        proc = subprocess.run([sys.executable, "-m", "sphfw", "run", str(config), "-o", str(disk / "run")],
                              capture_output=True, text=True, timeout=300, check=False)
        assert proc.returncode == 1, proc.stderr
        assert len(errors(proc.stderr)) == 1 and "No space left on device" in proc.stderr, proc.stderr
        assert not list((disk / "run").rglob(".*.tmp"))
        for path in (disk / "run" / "snapshots").glob("snap_*.h5"):
            with h5py.File(path) as fh:
                assert fh["x"].shape == (306, 2)
    finally:
        subprocess.run(["umount", str(disk)], check=False)


# --- 3. checkpoints and snapshots are checked before they are trusted ------------------------------

@pytest.fixture(scope="module")
def checkpointed(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    """A run stopped at step 20 with its checkpoint (checkpoint_minutes = 0: at every re-sort)."""
    folder = tmp_path_factory.mktemp("checkpointed")
    config = tiny_tank(folder, checkpoint_minutes=0)
    assert sphfw_cli("run", str(config), "-o", str(folder / "run")).exit_code == 0
    assert (folder / "run" / "checkpoint.h5").exists()
    return config, folder / "run"


def damaged_copy(run_dir: Path, tmp_path: Path, damage) -> Path:  # type: ignore[no-untyped-def]
    copy = tmp_path / "copy"
    shutil.copytree(run_dir, copy)
    with h5py.File(copy / "checkpoint.h5", "r+") as fh:
        damage(fh)
    return copy


@pytest.mark.parametrize(("damage", "message"), [
    (lambda fh: fh["fields"].__delitem__("v"), "does not match the checksum"),
    (lambda fh: fh["fields/x"].__setitem__((0, 0), 1e30), "does not match the checksum"),
    (lambda fh: fh.attrs.__delitem__("checksum"), "lacks checksum"),
    (lambda fh: fh.attrs.__setitem__("step", 40), "does not match the checksum"),
], ids=["no-velocity", "garbage-x", "no-checksum", "edited-step"])
def test_a_damaged_checkpoint_is_refused(checkpointed: tuple[Path, Path], tmp_path: Path, damage, message: str) -> None:  # type: ignore[no-untyped-def]
    """d678996 resumed with exit 0 from a checkpoint without its velocity or with garbage in it."""
    config, run_dir = checkpointed
    copy = damaged_copy(run_dir, tmp_path, damage)
    result = sphfw_cli("run", str(config), "--resume", str(copy), "--set", "run.max_steps=40")
    assert result.exit_code == 2, result.output
    assert message in result.stderr and "refused" in result.stderr


def test_a_checkpoint_of_another_scheme_is_refused_even_with_a_valid_checksum(
        checkpointed: tuple[Path, Path], tmp_path: Path) -> None:
    """The checksum holds, but the arrays are not the scheme's: shapes and finiteness are checked too."""
    from sphfw.checkpoint import ARRAY_GROUPS, CHECKPOINT_ATTRS, _checksum

    def reshape_and_resign(fh: h5py.File) -> None:
        v = fh["fields/v"][()]
        del fh["fields/v"]
        fh["fields/v"] = v[:, :1]
        groups = {g: {n: d[()] for n, d in fh[g].items()} for g in ARRAY_GROUPS}
        attrs = {k: fh.attrs[k] for k in CHECKPOINT_ATTRS if k != "checksum"}
        attrs = {k: v.item() if isinstance(v, np.generic) else v for k, v in attrs.items()}
        fh.attrs["checksum"] = _checksum(groups, attrs)

    config, run_dir = checkpointed
    copy = damaged_copy(run_dir, tmp_path, reshape_and_resign)
    result = sphfw_cli("run", str(config), "--resume", str(copy), "--set", "run.max_steps=40")
    assert result.exit_code == 2 and f"fields/v is float64 ({PARTICLES}, 1)" in result.stderr, result.stderr


def test_an_intact_checkpoint_still_resumes(checkpointed: tuple[Path, Path], tmp_path: Path) -> None:
    config, run_dir = checkpointed
    copy = tmp_path / "copy"
    shutil.copytree(run_dir, copy)
    result = sphfw_cli("run", str(config), "--resume", str(copy), "--set", "run.max_steps=40")
    assert result.exit_code == 0, result.output


@pytest.mark.parametrize("command", [("plot", "--field", "p"), ("export", "--vtk")])
def test_a_snapshot_of_inconsistent_shapes_is_refused_by_plot_and_export(
        checkpointed: tuple[Path, Path], tmp_path: Path, command: tuple[str, ...]) -> None:
    """d678996 exported a snapshot whose p had fewer rows than x without a word."""
    _, run_dir = checkpointed
    copy = tmp_path / "copy"
    shutil.copytree(run_dir, copy)
    last = max((copy / "snapshots").glob("snap_*.h5"))
    with h5py.File(last, "r+") as fh:
        p = fh["p"][()]
        del fh["p"]
        fh["p"] = p[:-5]
    result = sphfw_cli(command[0], str(copy), *command[1:])
    assert result.exit_code == 2, result.output
    assert f"p has shape ({PARTICLES - 5},)" in result.stderr and "Traceback" not in result.output


# --- 7. an output cadence cannot write without limit ------------------------------------------------

def test_an_output_cadence_of_millions_of_snapshots_is_refused(tmp_path: Path) -> None:
    """d678996 accepted output.every: 1e-9 and wrote one snapshot per step without limit."""
    config = tiny_tank(tmp_path)
    result = sphfw_cli("validate", str(config), "--set", "output.every=1e-9")
    assert result.exit_code == 2
    assert "would take 1,000,000,001 snapshots, more than output.max_snapshots = 10,000" in result.stderr
    assert sphfw_cli("validate", str(config), "--set", "output.every=2e-4").exit_code == 0  # 5,001
    raised = sphfw_cli("validate", str(config), "--set", "output.every=1e-5", "--set", "output.max_snapshots=200000")
    assert raised.exit_code == 0, raised.stderr


AS_FROM_A_TERMINAL = [sys.executable, "-c", ("import runpy, signal; signal.signal(signal.SIGINT, "
                      "signal.default_int_handler); runpy.run_module('sphfw', run_name='__main__')")]
"""``python -m sphfw`` with Ctrl-C raising KeyboardInterrupt, as in a terminal: pytest-xdist's
workers ignore SIGINT, a child inherits that, and Python then installs no handler of its own."""


# --- 8. an interrupt at any moment ------------------------------------------------------------------

def test_ctrl_c_at_any_moment_prints_one_line_and_exits_130(tmp_path: Path) -> None:
    """d678996 logged Ctrl-C as "ERROR run failed" with a traceback, a raw KeyboardInterrupt
    traceback reached the terminal in its first ~1.5 s, and the resume command it printed
    dropped the run's --set overrides (so that resume was refused)."""
    config = tiny_tank(tmp_path, max_steps=None, t_end=5.0, checkpoint_minutes=None)
    # from 1 s on: before that the interpreter may still be starting, before any of sphfw's code
    for delay in (1.0, 5.0):
        outdir = tmp_path / f"run-{delay}"
        proc = subprocess.Popen([*AS_FROM_A_TERMINAL, "run", str(config), "-o", str(outdir),
                                 "--set", "output.every=0.05"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                text=True)
        time.sleep(delay)
        proc.send_signal(signal.SIGINT)
        _, stderr = proc.communicate(timeout=120)
        assert proc.returncode == 130, stderr
        assert "Traceback" not in stderr and len(errors(stderr)) == 1, stderr
        log = (outdir / "run.log").read_text() if (outdir / "run.log").exists() else ""
        assert "failed" not in log and "Traceback" not in log
        if "--resume" in stderr:  # stopped while stepping: the checkpoint resumes with the printed command
            assert "interrupted by SIGINT" in log and "--set output.every=0.05" in stderr
            printed = shlex.split(stderr.split("continue with: ")[1])
            assert printed[:2] == ["sphfw", "run"]
            resumed = subprocess.run([sys.executable, "-m", "sphfw", *printed[1:], "--set", "run.t_end=0.2"],
                                     capture_output=True, text=True, timeout=300, check=False)
            assert resumed.returncode == 0, resumed.stderr


# --- 9. exit codes as documented ----------------------------------------------------------------------

def test_resume_with_another_outdir_or_overwrite_is_a_usage_error(tmp_path: Path) -> None:
    config = tiny_tank(tmp_path)
    for extra in (["-o", str(tmp_path / "elsewhere")], ["--overwrite"]):
        result = sphfw_cli("run", str(config), "--resume", str(tmp_path / "run"), *extra)
        assert result.exit_code == 2, result.output
        assert "--resume" in result.stderr and "internal error" not in result.stderr


@pytest.mark.parametrize(("override", "message"), [
    ("physics.initial_condition=taylor_green", "taylor_green works in 2 and 3 dimensions, not in the scene's 1"),
    ("scene.dx=true", "scene.dx: Value error, a number is expected here, not true/false"),
    ("run.t_end=" + "1" * 5000, "the value is not valid YAML or too large"),
])
def test_bad_values_are_config_errors_naming_the_override(override: str, message: str) -> None:
    """d678996: taylor_green in 1D raised an IndexError (exit 1), dx: true ran as dx = 1 m, an
    integer of thousands of digits was a ValueError; an error at an overridden key named the file."""
    result = sphfw_cli("validate", str(CONFIGS / "sod_shock_tube_1d.yaml"), "--set", override)
    assert result.exit_code == 2, result.output
    assert message in result.stderr and "internal error" not in result.stderr
    assert result.stderr.startswith(f"sphfw: error: --set {override!r}: ") or "too large" in message


def test_a_huge_integer_in_a_config_file_is_a_config_error(tmp_path: Path) -> None:
    path = tmp_path / "huge.yaml"
    path.write_text("scene:\n  dx: " + "1" * 5000 + "\n")
    result = sphfw_cli("validate", str(path))
    assert result.exit_code == 2 and "an integer of more than 4,300 digits" in result.stderr


def test_an_internal_error_before_a_run_points_to_no_run_log(monkeypatch: pytest.MonkeyPatch) -> None:
    """d678996 said "the run's run.log has the traceback" when no run.log had been written."""
    def broken(*args: object, **kwargs: object) -> None:
        raise RuntimeError("a bug")

    monkeypatch.setattr("sphfw.config.load_config", broken)
    result = sphfw_cli("run", str(CONFIGS / "sod_shock_tube_1d.yaml"))
    assert result.exit_code == 1 and "internal error: RuntimeError: a bug" in result.stderr
    assert "run.log" not in result.stderr


# --- 11. untrusted configs ----------------------------------------------------------------------------

def test_a_config_cannot_raise_the_particle_limit_set_outside_it(tmp_path: Path) -> None:
    """d678996 let scene.max_particles in a config lift the guard to any size."""
    config = tiny_tank(tmp_path)
    big = ["--set", "scene.dx=0.0002", "--set", "scene.max_particles=1000000000000"]  # 9e6 particles
    refused = sphfw_cli("validate", str(config), *big, "--max-particles", "1000000")
    assert refused.exit_code == 2 and "more than the limit of 1,000,000" in refused.stderr
    from_env = sphfw_cli("validate", str(config), *big, env={"SPHFW_MAX_PARTICLES": "1000000"})
    assert from_env.exit_code == 2 and "more than the limit of 1,000,000" in from_env.stderr
    lowered = sphfw_cli("validate", str(config), "--set", "scene.max_particles=100")
    assert lowered.exit_code == 2 and "more than scene.max_particles = 100" in lowered.stderr


def test_a_scene_needing_more_memory_than_the_machine_has_is_refused_before_allocating(tmp_path: Path) -> None:
    result = sphfw_cli("validate", str(tiny_tank(tmp_path)), "--set", "scene.dx=0.000002",
                       "--set", "scene.max_particles=1000000000000", env={"SPHFW_MAX_PARTICLES": str(10**12)})
    assert result.exit_code == 2 and "GiB of memory" in result.stderr and "available" in result.stderr


def test_a_yaml_list_of_half_a_million_items_is_refused_quickly() -> None:
    """d678996 took 18 s and 550 MB to parse such a list before refusing it; composing now stops
    at the limit. The bound (3 s) leaves a loaded CI machine ten times today's 0.3 s."""
    text = "scene:\n  dx: [" + ",".join(["1"] * 500_000) + "]\n"
    start = time.perf_counter()
    with pytest.raises(ConfigError, match=f"more than {MAX_CONFIG_NODES} values"):
        safe_yaml(text, "big.yaml")
    assert time.perf_counter() - start < 3.0


# --- 13. progress in a log file -----------------------------------------------------------------------

def test_progress_without_a_terminal_is_lines_not_carriage_returns(tmp_path: Path) -> None:
    """d678996 wrote thousands of carriage-return updates of its bar into a redirected log."""
    config = tiny_tank(tmp_path, progress=True, max_steps=300)
    proc = subprocess.run([sys.executable, "-m", "sphfw", "run", str(config), "-o", str(tmp_path / "run")],
                          capture_output=True, text=True, timeout=300, check=False)
    assert proc.returncode == 0, proc.stderr
    assert "\r" not in proc.stderr
    progress = [line for line in proc.stderr.splitlines() if line.startswith("sphfw: t = ")]
    assert 1 <= len(progress) <= 5 and "step 300" in progress[-1], proc.stderr
