"""`drake-carry report`: regenerate the paper's results in one Markdown page."""

from __future__ import annotations

import argparse
from pathlib import Path

from drake_carry.commands.common import add_data_argument, dataset
from drake_carry.report import write_report


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_data_argument(parser)
    parser.add_argument("--out", required=True, help="folder for report.md and its figures")
    parser.add_argument("--quick", action="store_true",
                        help="a reduced report (a few trajectories) in under a minute")


def run(args: argparse.Namespace) -> tuple[dict, str]:
    summary = write_report(dataset(args), Path(args.out), quick=args.quick)
    return summary, f"wrote {summary['report']} in {summary['wall_s']:.1f} s"
