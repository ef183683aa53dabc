"""Errors that are part of the public contract: each maps to an exit code of ``sphfw``."""
from __future__ import annotations


class SphfwError(Exception):
    """Base class of the errors ``sphfw`` reports as a message instead of a traceback."""

    exit_code = 1


class ConfigError(SphfwError):
    """Bad input: malformed YAML, unknown plugin or key, wrong type or value, missing file (exit 2)."""

    exit_code = 2


class InstabilityError(SphfwError):
    """The run went numerically unstable (exit 3); the message names the check, step and particles."""

    exit_code = 3
