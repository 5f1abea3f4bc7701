"""Exceptions that the command line maps to exit statuses."""


class BadInput(ValueError):
    """Input the user can fix (a file, a flag, a value); the CLI exits with status 2."""


class CommandFailed(RuntimeError):
    """The command ran but failed (e.g. a solver did not converge); the CLI exits with 1.

    `report` is still printed with `--json`, so that callers see what went wrong.
    """

    def __init__(self, message: str, report: dict) -> None:
        super().__init__(message)
        self.report = report
