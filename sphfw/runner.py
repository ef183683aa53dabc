"""The run loop: time stepping, output cadence, progress, diagnostics and the run folder."""
from __future__ import annotations

import contextlib
import json
import logging
import os
import platform
import shutil
import signal
import sys
import threading
import time as wallclock
from collections.abc import Iterator
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path
from typing import Any, Self

from tqdm import tqdm

from . import __version__
from .checkpoint import (
    CHECKPOINT_FILE,
    RunBookkeeping,
    can_checkpoint,
    restore,
    write_checkpoint,
)
from .config import ResolvedConfig
from .errors import ConfigError, InstabilityError, OutputError, RunInterrupted
from .io import (
    remove_stale_temporaries,
    write_diagnostics,
    write_snapshot,
    write_text,
    write_xdmf,
)
from .particles import FLUID
from .probes import Probes
from .registry import get_registry
from .simulation import Simulation

log = logging.getLogger("sphfw")


@dataclass
class RunResult:
    outdir: Path
    steps: int
    time: float
    compile_seconds: float
    step_seconds: float
    """Wall time spent stepping, over every session of a resumed run."""
    particles: int
    snapshots: int

    @property
    def particle_steps_per_second(self) -> float:
        return self.particles * self.steps / self.step_seconds if self.step_seconds > 0 else 0.0


CORE_DISTRIBUTIONS = ("numpy", "numba", "llvmlite", "pydantic", "h5py", "h5netcdf", "xarray", "scipy", "PyYAML",
                      "click", "tqdm")


def package_versions(cfg: ResolvedConfig) -> dict[str, str]:
    """Python's version and that of sphfw, the libraries it computes and writes with, and the
    distribution of every plugin the config chose: what a run's results depend on."""
    versions = {"python": platform.python_version(), "sphfw": __version__}
    registry = get_registry()
    chosen = {info.package for family, plugin in cfg.plugins.items()
              for info in registry.plugins.get(family, {}).values() if info.cls is type(plugin)}
    for dist in [*CORE_DISTRIBUTIONS, *sorted(chosen - {"sphfw"})]:
        try:
            versions[dist] = metadata.version(dist)
        except metadata.PackageNotFoundError:
            versions[dist] = "not installed"
    return versions


def default_outdir(cfg: ResolvedConfig) -> Path:
    return Path(cfg.output.dir) if cfg.output.dir else Path("runs") / Path(cfg.source).stem


RUN_MARKERS = ("config.yaml", "diagnostics.nc")
"""Files that show a folder holds an earlier sphfw run."""


def prepare_outdir(outdir: Path, overwrite: bool = False) -> Path | None:
    """Create ``outdir``; an earlier run there is moved aside, never overwritten, unless
    ``overwrite`` (then it is deleted). Returns where the earlier run went.

    A non-empty folder that is not a sphfw run is refused, never moved nor deleted: ``-o ~``
    must not touch a home directory.
    """
    kept = None
    try:
        if outdir.exists() and any(outdir.iterdir()):
            if not any((outdir / marker).exists() for marker in RUN_MARKERS):
                raise ConfigError(f"output folder {outdir} is not empty and holds no sphfw run; choose another -o")
            if overwrite:
                shutil.rmtree(outdir)
                (outdir / "snapshots").mkdir(parents=True)
                return None
            k = 1
            while (outdir.parent / f"{outdir.name}.previous-{k}").exists():
                k += 1
            kept = outdir.parent / f"{outdir.name}.previous-{k}"
            os.replace(outdir, kept)
        (outdir / "snapshots").mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ConfigError(f"cannot use output folder {outdir}: {exc.strerror or exc}") from None
    return kept


class _RunLogHandler(logging.FileHandler):
    """The run's ``run.log``. A failed write (the disk is full) is dropped instead of printing
    logging's traceback: the run reports the failure of its output files itself."""

    def handleError(self, record: logging.LogRecord) -> None:
        pass


def _attach_log(outdir: Path) -> logging.Handler:
    handler = _RunLogHandler(outdir / "run.log", encoding="utf-8")
    handler.setFormatter(logging.Formatter("%(asctime)s %(levelname)s %(message)s"))
    log.addHandler(handler)
    log.setLevel(logging.INFO)
    return handler


@contextlib.contextmanager
def _writing(path: Path, books: RunBookkeeping | None = None) -> Iterator[None]:
    """Turn a failed write into an OutputError naming the file, the reason and what is kept."""
    try:
        yield
    except OSError as exc:
        kept = ""
        if books is not None and books.snapshots:
            kept = f"; the {len(books.snapshots)} snapshots written before (to t = {books.snapshots[-1][0]:.6g} s) are intact"
        raise OutputError(f"cannot write {path}: {exc.strerror or exc}{kept}") from None


class _Output:
    """Snapshots, the XDMF index and the diagnostics of one run folder, and the next output time."""

    def __init__(self, outdir: Path, attrs: dict[str, Any], books: RunBookkeeping, probes: Probes,
                 probe_every: float) -> None:
        self.outdir = outdir
        self.books = books
        self.attrs = attrs
        self.probes = probes
        self.probe_every = probe_every

    def sample_probes(self, sim: Simulation) -> None:
        """Sample the probes if a probe time has come (at or after it: the steps do not land on them)."""
        if self.probes.probes and sim.state.time >= self.books.next_probe * (1 - 1e-9):
            self.books.probe_rows.append(self.probes.sample(sim))
            self.books.next_probe += self.probe_every

    def snapshot(self, state: Any, row: dict[str, Any]) -> None:
        snapshots = self.books.snapshots
        name = f"snapshots/snap_{len(snapshots):05d}.h5"
        with _writing(self.outdir / name, self.books):
            write_snapshot(self.outdir / name, state.fields, state.time, state.step)
        snapshots.append((state.time, name))
        self.books.rows.append(row)
        with _writing(self.outdir / "particles.xdmf", self.books):
            write_xdmf(self.outdir / "particles.xdmf", snapshots, state.fields)
        self.flush()

    def flush(self) -> None:
        probes = self.probes.dataset(self.books.probe_rows) if self.books.probe_rows else None
        with _writing(self.outdir / "diagnostics.nc", self.books):
            write_diagnostics(self.outdir / "diagnostics.nc", self.books.rows, self.attrs, probes)


class _StopSignals:
    """SIGINT and SIGTERM ask the run to stop at its next checkpoint instead of at once (a second
    SIGINT interrupts at once). Only the main thread can take signals; elsewhere this does nothing."""

    SIGNALS = (signal.SIGINT, signal.SIGTERM)

    def __init__(self) -> None:
        self.received: int | None = None
        self.previous: dict[int, Any] = {}

    def __enter__(self) -> Self:
        if threading.current_thread() is threading.main_thread():
            self.previous = {s: signal.signal(s, self._handle) for s in self.SIGNALS}
        return self

    def _handle(self, signum: int, frame: Any) -> None:
        self.received = signum
        signal.signal(signal.SIGINT, signal.default_int_handler)

    def __exit__(self, *exc: object) -> None:
        for signum, handler in self.previous.items():
            signal.signal(signum, handler)


class _Checkpoints:
    """Writes a checkpoint at the first re-sort step once ``minutes`` of wall time have passed
    since the last one, or a signal asked the run to stop."""

    def __init__(self, path: Path, minutes: float | None, config_yaml: str) -> None:
        self.path = path
        self.seconds = None if minutes is None else 60.0 * minutes
        self.config_yaml = config_yaml
        self.last = wallclock.monotonic()

    def maybe_write(self, sim: Simulation, books: RunBookkeeping, stop_requested: bool) -> bool:
        """Write one if it is due and possible; whether one was written."""
        due = stop_requested or (self.seconds is not None and wallclock.monotonic() - self.last >= self.seconds)
        if not (due and can_checkpoint(sim)):
            return False
        with _writing(self.path, books):
            write_checkpoint(self.path, sim, books, self.config_yaml)
        self.last = wallclock.monotonic()
        log.info("checkpoint at step %d, t = %.6g s", sim.state.step, sim.state.time)
        return True


def run(cfg: ResolvedConfig, outdir: Path | None = None, progress: bool | None = None, resume: bool = False,
        handle_signals: bool = False, overwrite: bool = False) -> RunResult:
    """Run a resolved config to its end time, writing the run folder of the public contract.

    ``resume`` continues the run in ``outdir`` from its checkpoint; ``handle_signals`` makes SIGINT
    and SIGTERM write a checkpoint and stop (``RunInterrupted``) instead of killing the run;
    ``overwrite`` deletes an earlier run in ``outdir`` instead of keeping it aside.
    """
    outdir = Path(outdir) if outdir is not None else default_outdir(cfg)
    t0 = wallclock.perf_counter()
    sim = Simulation.from_config(cfg)  # before touching the folder: a failure here loses nothing
    probes = Probes.from_config(cfg, sim.state.fields)
    books = restore(outdir / CHECKPOINT_FILE, sim, cfg.to_yaml()) if resume else None
    compile_seconds = wallclock.perf_counter() - t0
    kept = None if resume else prepare_outdir(outdir, overwrite)
    handler = _attach_log(outdir)
    try:
        if kept is not None:
            log.info("the earlier run in %s was kept as %s", outdir, kept)
            print(f"sphfw: the earlier run in {outdir} was kept as {kept}", file=sys.stderr)
        if books is not None:
            log.info("resumed from the checkpoint at step %d, t = %.6g s", sim.state.step, sim.state.time)
            for path in remove_stale_temporaries(outdir):
                log.info("removed %s, left by a write the stopped run did not finish", path)
        with _writing(outdir / "config.yaml"):
            write_text(outdir / "config.yaml", cfg.to_yaml())
        with _StopSignals() if handle_signals else contextlib.nullcontext() as signals:
            return _run(sim, outdir, cfg.run.progress if progress is None else progress, compile_seconds, books,
                        probes, signals)
    except Exception:
        log.exception("run failed")
        raise
    finally:
        log.removeHandler(handler)
        handler.close()


def _run(sim: Simulation, outdir: Path, show_progress: bool, compile_seconds: float, books: RunBookkeeping | None,
         probes: Probes, signals: _StopSignals | None) -> RunResult:
    cfg, state, ctx = sim.cfg, sim.state, sim.ctx
    log.info("sphfw %s: %d particles (%d fluid), dimension %d, h = %.4g m, c0 = %.4g m/s",
             __version__, state.n, int((state.fields["kind"] == FLUID).sum()), ctx.dimension, ctx.h, ctx.sound_speed)
    log.info("compiled passes: %s", sim.evaluate.scheme.path)
    log.info("set-up and compilation took %.2f s", compile_seconds)
    for family, params in zip(sim.evaluate.scheme.source.families_with_terms, sim.evaluate.params):
        log.info("run-time parameters of %s (%s): %s", family, type(cfg.plugins[family]).__name__, params)
    versions = package_versions(cfg)
    log.info("versions: %s", ", ".join(f"{k} {v}" for k, v in versions.items()))
    attrs = {"sphfw_version": __version__, "versions": json.dumps(versions), "config": cfg.to_yaml(),
             "compile_seconds": compile_seconds}
    t_end, every = cfg.run.t_end, cfg.output.every
    output = _Output(outdir, attrs, books or RunBookkeeping([], [], every), probes, cfg.output.probe_every or every)
    if books is None:
        probes.warn_near_walls(sim)
        output.sample_probes(sim)
        output.snapshot(state, sim.diagnostics(0.0))
    checkpoints = _Checkpoints(outdir / CHECKPOINT_FILE, cfg.run.checkpoint_minutes, cfg.to_yaml())
    max_steps = cfg.run.max_steps or sys.maxsize
    start = wallclock.perf_counter() - output.books.wall_seconds
    bar = tqdm(total=t_end, initial=state.time, unit="s", disable=not show_progress, file=sys.stderr,
               dynamic_ncols=True, bar_format="{l_bar}{bar}| t={n:.4f}/{total:.4g} s [{elapsed}<{remaining}{postfix}]")
    try:
        while state.time < t_end * (1 - 1e-12) and state.step < max_steps:
            sim.advance(min(t_end, output.books.next_output))  # land on output times exactly
            if state.step % 50 == 0:
                bar.update(state.time - bar.n)
                bar.set_postfix_str(f"step {state.step}, {state.step / (wallclock.perf_counter() - start):.0f} steps/s", refresh=False)
            output.sample_probes(sim)
            if state.time >= output.books.next_output * (1 - 1e-9):
                output.snapshot(state, sim.diagnostics(wallclock.perf_counter() - start))
                output.books.next_output += every
            output.books.wall_seconds = wallclock.perf_counter() - start
            stop = signals is not None and signals.received is not None
            if checkpoints.maybe_write(sim, output.books, stop) and stop:
                assert signals is not None and signals.received is not None
                raise _interrupted(signals.received, sim, outdir)
        bar.update(state.time - bar.n)
    except InstabilityError:
        with _writing(outdir / "failure_state.h5", output.books):
            write_snapshot(outdir / "failure_state.h5", state.fields, state.time, state.step)
        raise
    finally:
        bar.close()
        # diagnostics so far are kept whatever stopped the run; if their write fails too, the
        # first error is the one to report
        with contextlib.suppress(OutputError) if sys.exc_info()[0] is not None else contextlib.nullcontext():
            output.flush()
    step_seconds = wallclock.perf_counter() - start
    if sim.health is not None:
        sim.health.summary()
    if output.books.snapshots[-1][0] < state.time:
        output.snapshot(state, sim.diagnostics(step_seconds))
    result = RunResult(outdir, state.step, state.time, compile_seconds, step_seconds, state.n,
                       len(output.books.snapshots))
    log.info("finished: %d steps to t = %.6g s in %.2f s (%.3g particle-steps/s), %d snapshots",
             result.steps, result.time, step_seconds, result.particle_steps_per_second, result.snapshots)
    return result


def _interrupted(signum: int, sim: Simulation, outdir: Path) -> RunInterrupted:
    name = signal.Signals(signum).name
    log.info("stopped by %s after the checkpoint at step %d", name, sim.state.step)
    return RunInterrupted(f"stopped by {name} at step {sim.state.step}, t = {sim.state.time:.6g} s, after writing "
                          f"{outdir / CHECKPOINT_FILE}; continue with: sphfw run {sim.cfg.source} --resume {outdir}",
                          signum)
