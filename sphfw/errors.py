"""Errors that are part of the public contract: each maps to an exit code of ``sphfw``."""
from __future__ import annotations

RUN_LOG_NOTE = "sphfw: the traceback is in "
"""The start of the note a run adds to an unexpected exception it logged, naming its run.log."""


class SphfwError(Exception):
    """Base class of the errors ``sphfw`` reports as a message instead of a traceback."""

    exit_code = 1


class ConfigError(SphfwError):
    """Bad input: malformed YAML, unknown plugin or key, wrong type or value, missing file (exit 2)."""

    exit_code = 2


class InstabilityError(SphfwError):
    """The run went numerically unstable (exit 3); the message names the check, step and particles."""

    exit_code = 3


class RunInterrupted(SphfwError):
    """SIGINT or SIGTERM stopped the run after it wrote a checkpoint (exit 128 + the signal number)."""

    def __init__(self, message: str, signal_number: int) -> None:
        super().__init__(message)
        self.exit_code = 128 + signal_number


class OutputError(SphfwError):
    """The run could not write its output (disk full, folder made read-only, ...): exit 1, with
    every file written before intact (each is written to a temporary name and renamed)."""
