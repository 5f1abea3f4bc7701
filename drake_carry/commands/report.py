"""`drake-carry report`: regenerate the paper's results in one Markdown page."""

from __future__ import annotations

import argparse
from pathlib import Path

from drake_carry.commands.common import add_data_argument, add_engine_arguments, dataset, engine
from drake_carry.report import write_report
from drake_carry.table_model.weights import load_weights


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_data_argument(parser)
    parser.add_argument("--out", required=True, help="folder for report.md and its figures")
    parser.add_argument("--quick", action="store_true",
                        help="a reduced report (a few trajectories) in under a minute")
    parser.add_argument("--weights", action="append", default=[], metavar="FILE",
                        help="a weights JSON file {\"alpha\": [5], \"beta\": [4]} to compare "
                             "beside 'paper' and the shipped fits (repeatable)")
    add_engine_arguments(parser, "sections' OC solves and predictor replays")


def run(args: argparse.Namespace) -> tuple[dict, str]:
    for spec in args.weights:
        load_weights(spec)  # a named file that cannot be read is bad input: fail before writing
    with engine(args) as runs:
        summary = write_report(dataset(args), Path(args.out), quick=args.quick,
                               extra_weights=args.weights, engine=runs)
    return summary, f"wrote {summary['report']} in {summary['wall_s']:.1f} s"
