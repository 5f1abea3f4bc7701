"""Exceptions that the command line maps to exit statuses."""


class BadInput(ValueError):
    """Input the user can fix (a file, a flag, a value); the CLI exits with status 2."""
