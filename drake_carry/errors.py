"""Exceptions that the command line maps to exit statuses, and a settings check."""

import dataclasses
import math


class BadInput(ValueError):
    """Input the user can fix (a file, a flag, a value); the CLI exits with status 2."""


class CommandFailed(RuntimeError):
    """The command ran but failed (e.g. a solver did not converge); the CLI exits with 1.

    `report` is still printed with `--json`, so that callers see what went wrong.
    """

    def __init__(self, message: str, report: dict) -> None:
        super().__init__(message)
        self.report = report


def require_nonnegative(settings, section: str, positive: tuple[str, ...] = ()) -> None:
    """Raise ValueError naming `section.field` for the first field of the dataclass
    `settings` that is not a finite number >= 0, or not > 0 for the fields in
    `positive`."""
    for field in dataclasses.fields(settings):
        value = getattr(settings, field.name)
        if not (math.isfinite(value) and value >= 0):
            raise ValueError(f"{section}.{field.name} must be a finite number >= 0, got {value}")
        if field.name in positive and value == 0:
            raise ValueError(f"{section}.{field.name} must be > 0, got 0")
