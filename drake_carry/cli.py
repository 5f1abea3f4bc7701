"""Command-line entry point: parses arguments and dispatches to `drake_carry.commands`.

Every subcommand accepts `--json`, which prints one JSON object as the last line of
standard output. Exit status: 0 success, 2 bad input, 1 internal failure.
"""

from __future__ import annotations

import argparse
import importlib
import json
import os
import sys
from typing import Sequence

from drake_carry.cores import CONTROLLER_PROCESS_VARIABLE, controller_in_own_process
from drake_carry.errors import BadInput, CommandFailed
from drake_carry.files import json_safe

# Subcommand name -> module in drake_carry.commands defining `add_arguments(parser)`
# and `run(args) -> (report: dict, human_readable_text: str)`.
COMMANDS: dict[str, tuple[str, str]] = {
    "generate": ("generate", "Generate one table trajectory with the OC model."),
    "compare": ("compare", "Compare OC trajectories with every measured mean path."),
    "report": ("report", "Regenerate the paper's results as one Markdown page."),
    "walk-plan": ("walk_plan", "Plan CoM and footsteps along a path with the NMPC WPG."),
    "assess-prediction": ("assess_prediction", "Assess the table path predictor (Table I)."),
    "stand": ("stand", "TALOS standing under the whole-body controller, optionally pushed."),
    "walk": ("walk", "TALOS walking a path: NMPC walking pattern generator and "
                     "whole-body controller."),
    "ioc": ("ioc", "Fit the OC model's cost weights to the measured mean paths (IOC)."),
    "follow": ("follow", "TALOS walking its partner's side of a replayed carriage, "
                         "led by the predictor."),
    "carry": ("carry", "TALOS and a simulated human carrying the table (physical), "
                       "led by the predictor."),
    "sweep": ("sweep", "Run a grid of scenario settings (local cores or a Dask cluster), "
                       "resumable, summarised."),
}


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # exit 2 with a one-line message
        self.exit(2, f"drake-carry: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser for every subcommand."""
    parser = _Parser(prog="drake-carry", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for name, (module_name, help_text) in COMMANDS.items():
        module = importlib.import_module(f"drake_carry.commands.{module_name}")
        command = sub.add_parser(name, help=help_text, description=help_text)
        command.add_argument("--json", action="store_true", help="print one JSON object last")
        module.add_arguments(command)
        command.set_defaults(run=module.run)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run one subcommand; returns the process exit status."""
    args = build_parser().parse_args(argv)
    os.environ.setdefault(CONTROLLER_PROCESS_VARIABLE, "auto")  # a spare core solves the QP
    try:
        controller_in_own_process()  # a bad value is bad input before anything runs
        report, text = args.run(args)
    except BadInput as error:
        print(f"drake-carry {args.command}: error: {error}", file=sys.stderr)
        return 2
    except CommandFailed as failure:
        print(f"drake-carry {args.command}: failed: {failure}", file=sys.stderr)
        if args.json:
            print(json.dumps(json_safe(failure.report)))
        return 1
    except KeyboardInterrupt:
        print(f"drake-carry {args.command}: interrupted", file=sys.stderr)
        return 130
    if text:
        print(text)
    if args.json:
        print(json.dumps(json_safe(report)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
