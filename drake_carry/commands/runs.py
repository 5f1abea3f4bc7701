"""Scenario commands run in-process from plain data, as their command lines would: what a
sweep's workers and the benchmarks run."""

from __future__ import annotations

import argparse
import importlib
import json
from types import ModuleType

from drake_carry.scenarios.grid import SCENARIOS
from drake_carry.sweep.rows import RunSpec


def command_report(command: ModuleType, argv: list[str]) -> dict:
    """The JSON report of `command` (a `drake_carry.commands` module) run with `argv`."""
    parser = argparse.ArgumentParser()
    command.add_arguments(parser)
    report, _ = command.run(parser.parse_args(argv))
    return report


def run_spec(spec: RunSpec, data: str | None = None) -> dict:
    """`drake-carry <spec.name> --quiet --set KEY=VALUE ...` (one `--set` per override;
    `--data` if given and the command reads data): its report."""
    if spec.name not in SCENARIOS:
        raise ValueError(f"not a scenario command: {spec.name}")
    command = importlib.import_module(f"drake_carry.commands.{spec.name}")
    argv = ["--quiet", *(f"--set={name}={json.dumps(value)}"
                         for name, value in spec.overrides.items())]
    if data is not None and spec.name in ("follow", "carry"):
        argv += ["--data", data]
    return command_report(command, argv)
