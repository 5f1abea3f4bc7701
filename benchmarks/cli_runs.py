"""Running a `drake-carry` command in-process, as its command line would, for benchmarks."""

from __future__ import annotations

import argparse
from types import ModuleType


def command_report(command: ModuleType, argv: list[str]) -> dict:
    """The JSON report of `command` (a `drake_carry.commands` module) run with `argv`."""
    parser = argparse.ArgumentParser()
    command.add_arguments(parser)
    report, _ = command.run(parser.parse_args(argv))
    return report
