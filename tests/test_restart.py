"""Checkpoint and restart (issue 11): a stopped run resumed with ``--resume`` ends bit for bit
where an unstopped one does, whether it was killed outright (SIGKILL, after a checkpoint) or
asked to stop (SIGTERM, SIGINT: a checkpoint is written first).

Exact equality, not a tolerance: the resumed run must take the same steps (dt sequence) over the
same pairs in the same order, so any difference at all means state was lost or rebuilt.
"""
from __future__ import annotations

import re
import signal
import subprocess
import sys
import time
from pathlib import Path
from xml.etree import ElementTree

import h5py
import numpy as np
import pytest
import xarray as xr

from sphfw.config import load_config
from sphfw.errors import ConfigError
from sphfw.runner import run

CONFIG = Path(__file__).parents[1] / "configs" / "dam_break_2d.yaml"
# 518 particles, about 2,100 steps to t = 1 s: a second or two of stepping, long enough to stop it midway.
SETTINGS = ("scene.dx=0.1", "run.t_end=1.0", "output.every=0.1", "output.probe_every=0.02",
            "output.probes={wall: {point: [4.0, 0.2]}}")


def command(outdir: Path, resume: bool = False, checkpoint_minutes: str = "0", extra: tuple[str, ...] = ()) -> list[str]:
    overrides = [f"--set={s}" for s in (*SETTINGS, f"run.checkpoint_minutes={checkpoint_minutes}", *extra)]
    where = ["--resume" if resume else "-o", str(outdir)]
    return [sys.executable, "-m", "sphfw", "run", str(CONFIG), *overrides, "--no-progress", *where]


def checkpoint_steps(outdir: Path) -> list[int]:
    log = outdir / "run.log"
    return [int(s) for s in re.findall(r"checkpoint at step (\d+)", log.read_text())] if log.exists() else []


def stop_after_checkpoint(outdir: Path, signum: int, checkpoint_minutes: str = "0", min_step: int = 300) -> subprocess.CompletedProcess[str]:
    """Start a run, wait until it has checkpointed beyond ``min_step`` (or, with checkpoints off,
    reached its second snapshot), send ``signum`` and wait for it to end."""
    proc = subprocess.Popen(command(outdir, checkpoint_minutes=checkpoint_minutes), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and proc.poll() is None:
        started = max(checkpoint_steps(outdir), default=0) >= min_step if checkpoint_minutes == "0" \
            else len(list((outdir / "snapshots").glob("snap_*.h5"))) >= 2
        if started:
            proc.send_signal(signum)
            break
        time.sleep(0.02)
    stdout, stderr = proc.communicate(timeout=120)
    return subprocess.CompletedProcess(proc.args, proc.returncode, stdout, stderr)


def assert_same_run(resumed: Path, unstopped: Path) -> None:
    names = sorted(p.name for p in (unstopped / "snapshots").glob("snap_*.h5"))
    assert names == sorted(p.name for p in (resumed / "snapshots").glob("snap_*.h5"))
    for name in names:
        with h5py.File(resumed / "snapshots" / name) as a, h5py.File(unstopped / "snapshots" / name) as b:
            assert a.attrs["step"] == b.attrs["step"] and a.attrs["time"] == b.attrs["time"], name
            for field in b:
                assert np.array_equal(a[field][()], b[field][()]), f"{name}: {field} differs"
    with xr.open_dataset(resumed / "diagnostics.nc") as a, xr.open_dataset(unstopped / "diagnostics.nc") as b:
        for name in ("dt", "step", "mechanical_energy", "neighbour_list_builds", "probe_time", "probe_wall_p"):
            assert np.array_equal(a[name].values, b[name].values), name


@pytest.fixture(scope="module")
def unstopped(tmp_path_factory: pytest.TempPathFactory) -> Path:
    outdir = tmp_path_factory.mktemp("restart") / "unstopped"
    proc = subprocess.run(command(outdir, checkpoint_minutes="null"), capture_output=True, text=True, check=False)
    assert proc.returncode == 0, proc.stderr
    assert not (outdir / "checkpoint.h5").exists()
    return outdir


def assert_output_readable(outdir: Path) -> None:
    """Every finished file of a run folder opens and reads in full."""
    for path in sorted((outdir / "snapshots").glob("*.h5")):
        with h5py.File(path) as fh:
            for name in fh:
                fh[name][()]
    ElementTree.parse(outdir / "particles.xdmf")
    with xr.open_dataset(outdir / "diagnostics.nc") as ds:
        ds.load()


@pytest.mark.slow
def test_ten_sigkills_at_random_moments_lose_nothing_and_the_run_ends_as_if_never_stopped(
        unstopped: Path, tmp_path: Path) -> None:
    """Issue 12, acceptance 3: each time, the run (fresh, then resumed) is killed at a random
    moment after it has passed its last resume point by one checkpoint: while stepping, writing a
    snapshot, the diagnostics or a checkpoint. After every kill all finished files read back."""
    outdir = tmp_path / "killed"
    rng = np.random.default_rng(12)
    resumed_from = -1
    for kill in range(10):
        proc = subprocess.Popen(command(outdir, resume=kill > 0), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        deadline = time.monotonic() + 120
        while max(checkpoint_steps(outdir), default=-1) <= resumed_from and proc.poll() is None:
            assert time.monotonic() < deadline, "no checkpoint within 2 minutes"
            time.sleep(0.005)
        time.sleep(rng.uniform(0.0, 0.05))
        proc.kill()
        proc.communicate(timeout=60)
        assert proc.returncode == -signal.SIGKILL, f"kill {kill + 1}: the run ended before it was killed"
        assert_output_readable(outdir)
        with h5py.File(outdir / "checkpoint.h5") as fh:
            resumed_from = int(fh.attrs["step"])
    finished = subprocess.run(command(outdir, resume=True), capture_output=True, text=True, check=False)
    assert finished.returncode == 0, finished.stderr
    assert not list(outdir.rglob(".*.tmp")), "the killed writes' temporary files were not cleared"
    assert_same_run(outdir, unstopped)


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGINT])
def test_a_stop_signal_writes_a_checkpoint_and_stops(signum: int, unstopped: Path, tmp_path: Path) -> None:
    """With periodic checkpoints off, the signal alone makes the run write one (within 20 steps);
    SIGTERM's is then resumed (SIGINT's handler is the same)."""
    outdir = tmp_path / "stopped"
    stopped = stop_after_checkpoint(outdir, signum, checkpoint_minutes="null")
    assert stopped.returncode == 128 + signum, stopped.stderr
    assert "--resume" in stopped.stderr and "Traceback" not in stopped.stderr
    with h5py.File(outdir / "checkpoint.h5") as fh:
        step = int(fh.attrs["step"])
    assert step % 20 == 0 and f"at step {step}" in stopped.stderr
    if signum == signal.SIGTERM:
        resumed = subprocess.run(command(outdir, resume=True), capture_output=True, text=True, check=False)
        assert resumed.returncode == 0, resumed.stderr
        assert_same_run(outdir, unstopped)


def test_resume_refuses_a_config_that_computes_something_else(unstopped: Path, tmp_path: Path) -> None:
    """Only where the run stops and how it reports may change; and a folder must hold a checkpoint."""
    cfg = load_config(CONFIG, [*SETTINGS, "run.max_steps=40", "run.checkpoint_minutes=0", "run.progress=false"])
    run(cfg, tmp_path / "run")
    longer = load_config(CONFIG, [*SETTINGS, "run.max_steps=60", "run.progress=false"])
    assert run(longer, tmp_path / "run", resume=True).steps == 60
    changed = load_config(CONFIG, [*SETTINGS, "physics.viscosity.alpha=0.2"])
    with pytest.raises(ConfigError, match=r"differs .* at physics\.viscosity\.alpha; a resumed run may change only"):
        run(changed, tmp_path / "run", resume=True)
    with pytest.raises(ConfigError, match="holds no checkpoint"):
        run(longer, unstopped, resume=True)


def test_config_changes_are_named_down_to_the_list_entry_and_a_left_out_key_is_a_null() -> None:
    from sphfw.checkpoint import _config_changes

    before = "scene: {walls: [{inner: {lower: [0, 0], upper: [1, 1]}, polyline: null, layers: 3}]}\n"
    assert _config_changes(before, "scene: {walls: [{inner: {lower: [0, 0], upper: [1, 1]}, layers: 3}]}\n") == []
    assert _config_changes(before, "scene: {walls: [{inner: {lower: [0, 0], upper: [1, 2]}, layers: 3}]}\n") == [
        "scene.walls.0.inner.upper.1"]
    assert _config_changes(before, "scene: {walls: []}\n") == ["scene.walls"]

