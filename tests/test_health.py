"""Health checks (issue 9, acceptance 1): each check, provoked in a real run, stops it with exit
code 3 and a message naming the check, the step, the time and the particles; the snapshots
written before stay readable and the state at failure is dumped."""
from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from conftest import CONFIGS
from helpers import assert_kept

import sphfw
from sphfw.errors import InstabilityError
from sphfw.simulation import Simulation

TANK = CONFIGS / "hydrostatic_tank_2d.yaml"
DAM_BREAK = CONFIGS / "dam_break_2d.yaml"
SOD = CONFIGS / "sod_shock_tube_1d.yaml"
CHECKS = ("density", "mach", "clumping", "energy", "domain", "leakage", "neighbours")
"""The checks a scene can trip besides 'finite'; each test turns on only the one it provokes."""


def only(check: str, *settings: str) -> list[str]:
    quiet = [f"run.health.{other}.action=off" for other in CHECKS if other != check]
    return [*quiet, f"run.health.{check}.action=fail", *settings]


def sphfw_run(config: Path, outdir: Path, overrides: list[str]) -> subprocess.CompletedProcess[str]:
    sets = [arg for item in overrides for arg in ("--set", item)]
    return subprocess.run([sys.executable, "-m", "sphfw", "run", str(config), "-o", str(outdir), *sets],
                          capture_output=True, text=True, check=False)


def assert_stopped_by(check: str, done: subprocess.CompletedProcess[str], outdir: Path, *words: str) -> None:
    assert done.returncode == 3, done.stderr
    assert f"check '{check}' failed at step" in done.stderr and " s: " in done.stderr, done.stderr
    for word in words:
        assert word in done.stderr, (word, done.stderr)
    assert "Traceback" not in done.stderr
    assert_kept(outdir)


@pytest.mark.parametrize(("check", "config", "settings", "words"), [
    # c0 = 3 m/s instead of 10 sqrt(g H): the column, released from rho0, compresses past 1.5 rho0
    ("density", TANK, ["scene.dx=0.1", "physics.eos={name: tait, gamma: 7.0, c0: 3.0}", "scene.hydrostatic_start=false"],
     ["fluid density", "outside [0.1, 1.5] rho0", "ids ["]),
    # c0 = 5 m/s: the surge front runs at 2 sqrt(g H) ~ 4 m/s and beyond, Mach 0.5 within 0.1 s
    ("mach", DAM_BREAK, ["scene.dx=0.1", "physics.eos={name: tait, gamma: 7.0, c0: 5.0}"],
     ["Mach number", "above 0.5", "ids ["]),
    # the collapsing column's particles close in below 0.8 dx at the toe within 0.1 s
    ("clumping", DAM_BREAK, ["scene.dx=0.1", "run.health.clumping.fraction=0.8"], ["closer than 0.8 dx", "ids ["]),
    # explicit Euler without viscosity on a sloshing tank gains energy every step (its
    # amplification factor exceeds 1 for oscillations)
    ("energy", TANK, ["scene.dx=0.1", "scene.fluid=[{box: {lower: [0.0, 0.0], upper: [1.0, 1.0]}, velocity: [1.0, 0.0]}]",
                      "physics.integrator=euler", "physics.viscosity=none", "run.health.energy.growth=0.01"],
     ["total energy grew", "limit 0.01"]),
    # no walls: the block falls out of the bottom of its domain at t = sqrt(2 * 0.5 / g) = 0.32 s
    ("domain", TANK, ["scene.dx=0.1", "scene.walls=[]", "scene.domain={lower: [-0.5, -0.5], upper: [1.5, 1.5]}"],
     ["left the domain", "ids ["]),
    # the tank's water thrown at its left wall at 20 m/s (Mach 0.45): the dynamic wall particles'
    # pressure, which grows with their compression, cannot stop it within the 3 layers
    ("leakage", TANK, ["scene.dx=0.1", "run.t_end=0.5",
                       "scene.fluid=[{box: {lower: [0.0, 0.0], upper: [1.0, 1.0]}, velocity: [-20.0, 0.0]}]"],
     ["inside or behind a wall", "ids ["]),
    # Sod's tube, coarse: the free ends' h grows as they expand into vacuum, past 1.5 times the
    # start's largest (0.052 m, at the right end) by t = 0.035 s (its bound h_max is 0.16 m)
    ("neighbours", SOD, ["scene.dx=0.005", "scene.fluid.1.dx=0.04", "run.health.neighbours.h_ratio=1.5"],
     ["fluid smoothing length", "more than 1.5 times outside the start's range (at the start 0.004895 to 0.05161 m",
      "ids ["]),
])
def test_each_check_stops_a_run_that_trips_it(tmp_path: Path, check: str, config: Path, settings: list[str],
                                              words: list[str]) -> None:
    done = sphfw_run(config, tmp_path, only(check, "output.every=0.05", *settings))
    assert_stopped_by(check, done, tmp_path, *words)


def poison_a_velocity_after_step_ten(monkeypatch: pytest.MonkeyPatch) -> None:
    """Put a NaN into particle 7's velocity after the tenth step of every run."""
    advance = Simulation.advance

    def poisoned(sim: Simulation, t_stop: float = np.inf) -> float:
        if sim.state.step == 10:
            sim.state.fields["v"][7, 1] = np.nan
        return advance(sim, t_stop)

    monkeypatch.setattr(Simulation, "advance", poisoned)


def test_a_non_finite_value_stops_the_run(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """No config makes a NaN without something else failing first (the neighbour search sees
    particles fly away), so one is put into a particle's velocity after the tenth step."""
    poison_a_velocity_after_step_ten(monkeypatch)
    cfg = sphfw.load_config(TANK, ["scene.dx=0.1", "output.every=0.001", "run.progress=false"])
    # within the step the NaN velocity moves its particle to NaN, and the pair loop passes it on
    with pytest.raises(InstabilityError, match=r"check 'finite' failed at step 11, t = .* s: non-finite x for \d+ "
                                               r"particles; particles \(first \d\) ids \[.*\] at \[\[nan") as caught:
        sphfw.run(cfg, tmp_path)
    assert caught.value.exit_code == 3
    assert_kept(tmp_path)


def test_a_warning_check_logs_once_and_the_run_goes_on(tmp_path: Path) -> None:
    done = sphfw_run(DAM_BREAK, tmp_path, ["scene.dx=0.1", "run.t_end=0.3", "output.every=0.1",
                                           "run.health.clumping.action=warn", "run.health.clumping.fraction=0.8"])
    assert done.returncode == 0, done.stderr
    log = (tmp_path / "run.log").read_text()
    assert log.count("check 'clumping' warned at step") == 1, log
    assert "check 'clumping' warned at" in log and "steps" in log  # the count at the end


def test_a_gas_is_not_held_to_the_weakly_compressible_checks() -> None:
    """Sod's tube: density 0.125 rho0 on the right and Mach numbers above 1 in the shock are
    the flow, not a failure; the density and Mach checks do not apply to a gas EOS."""
    sim = Simulation.from_config(sphfw.load_config(CONFIGS / "sod_shock_tube_1d.yaml", ["scene.dx=0.005",
                                                                                      "scene.fluid.1.dx=0.04"]))
    assert sim.health is not None
    assert sim.health.actions["density"] == "off" and sim.health.actions["mach"] == "off"
    while sim.state.time < 0.05:
        sim.advance()
    assert not sim.health.warnings  # not even the Mach number's warning (it used to log one)


def test_a_runaway_smoothing_length_stops_the_run(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Issue 35, item 4: h of 2 m, then 30 m (a smoothing length off by the scene's rho0) ran to
    the end with exit 0. With h 30 times its start (put in after the fifth step of a constant-h
    tank, whose h nothing recomputes: 1.5 dx = 0.15 m becomes 4.5 m) 'neighbours' stops the run
    at the next step, naming it."""
    advance = Simulation.advance

    def spoilt(sim: Simulation, t_stop: float = np.inf) -> float:
        if sim.state.step == 5:
            sim.state.fields["h"] *= 30.0
        return advance(sim, t_stop)

    monkeypatch.setattr(Simulation, "advance", spoilt)
    cfg = sphfw.load_config(TANK, ["scene.dx=0.1", "output.every=0.001", "run.progress=false"])
    with pytest.raises(InstabilityError, match=r"check 'neighbours' failed at step 6, t = .* s: fluid smoothing "
                                               r"length 4.5 to 4.5 m, more than 10 times outside the start's range "
                                               r"\(at the start 0.1\d* to 0.15 m.*; particles \(first 5\) ids") as caught:
        sphfw.run(cfg, tmp_path)
    assert caught.value.exit_code == 3
    assert_kept(tmp_path)


def test_a_neighbour_count_explosion_stops_the_run(monkeypatch: pytest.MonkeyPatch) -> None:
    """h four times its start, inside h_ratio = 10, crowds a good part of the tank into a
    2D particle's support: past neighbour_ratio = 2 (set for the test; the default 10 allows a
    constant-h gas shock's compression) times the reference, a full stencil of (6 h/dx + 1)^2 = 77."""
    cfg = sphfw.load_config(TANK, ["scene.dx=0.05", "run.progress=false", "run.health.neighbours.neighbour_ratio=2"])
    sim = Simulation.from_config(cfg)
    sim.advance()
    sim.state.fields["h"] *= 4.0
    with pytest.raises(InstabilityError, match=r"check 'neighbours' failed at step 2, .* fluid particles with up to "
                                               r"\d+ neighbours, more than 2 times the start's largest count"):
        sim.advance()


def test_a_warning_reaches_the_terminal_once_and_the_summary_counts_it(tmp_path: Path) -> None:
    """Issue 35, item 5: a warning used to go to run.log only. Its first firing is shown on
    stderr (once per check) and the run's last line counts the steps each check warned at."""
    done = sphfw_run(DAM_BREAK, tmp_path, ["scene.dx=0.1", "run.t_end=0.3", "output.every=0.1",
                                           "run.health.clumping.action=warn", "run.health.clumping.fraction=0.8"])
    assert done.returncode == 0, done.stderr
    assert done.stderr.count("sphfw: warning: check 'clumping' warned at step") == 1, done.stderr
    last = done.stderr.strip().splitlines()[-1]
    assert re.fullmatch(r"sphfw: \d+ health warnings?: (\w+ x [\d,]+ steps?, )*clumping x [\d,]+ steps?(, \w+ x [\d,]+ "
                        r"steps?)* \(run.log has the first of each\)", last), last


def test_the_summary_line_counts_each_check() -> None:
    health = Simulation.from_config(sphfw.load_config(TANK, ["scene.dx=0.1", "run.progress=false"])).health
    assert health is not None and health.summary_line() is None
    health.warnings.update({"clumping": 18493, "mach": 2, "domain": 1})
    assert health.summary_line() == ("3 health warnings: clumping x 18,493 steps, mach x 2 steps, domain x 1 step "
                                     "(run.log has the first of each)")


def test_a_snapshot_with_a_nan_is_never_written() -> None:
    """Issue 35, item 5: with finite: warn a run stepped on with NaN positions and wrote 10 of 11
    snapshots full of them, exit 0. Health.check_snapshot refuses such a state, naming the field
    and the particles, whatever the check's action."""
    cfg = sphfw.load_config(TANK, ["scene.dx=0.1", "run.progress=false", "run.health.finite.action=warn"])
    sim = Simulation.from_config(cfg)
    assert sim.health is not None
    sim.health.check_snapshot(sim.state)  # a finite state passes
    sim.state.fields["v"][3, 0] = np.nan
    with pytest.raises(InstabilityError, match=r"check 'finite' failed at step 0, t = 0 s: non-finite v for 1 "
                                               r"particles, in the snapshot about to be written .*; particles "
                                               r"\(first 1\) ids \[\d+\]") as caught:
        sim.health.check_snapshot(sim.state)
    assert caught.value.exit_code == 3


def test_a_run_with_finite_warn_stops_before_writing_nan(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    poison_a_velocity_after_step_ten(monkeypatch)
    cfg = sphfw.load_config(TANK, ["scene.dx=0.1", "output.every=0.01", "run.progress=false",
                                   "run.health.finite.action=warn"])
    with pytest.raises(InstabilityError, match=r"check 'finite' failed .* in the snapshot about to be written"):
        sphfw.run(cfg, tmp_path)
    assert_kept(tmp_path)  # every snapshot written is finite, the NaN state is in failure_state.h5
