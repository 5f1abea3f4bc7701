"""`drake-carry sweep GRID.yaml --out RUNS.csv`: a grid of scenario settings, one run per
combination, on the sweep engine (local cores by default, a Dask cluster with
`--scheduler`), summarised.

    drake-carry sweep GRID.yaml --out RUNS.csv [--workers N] [--scheduler tcp://HOST:PORT]
                      [--data D] [--quiet] [--json]

Each run is `drake-carry <scenario> --set KEY=VALUE ...` with the run's settings; its
report is appended to RUNS.csv as it finishes (with the settings, a key and the code's
version: the package's and a digest of its files, `sweep.code_version`). Interrupted
(Ctrl-C), the same command resumes: runs already in RUNS.csv from the same code are not
run again (a run of an earlier version of the code is, its new row appended). A run
that fails is a row with its `error`. The summary (RUNS.md, the runs grouped by the
settings, and RUNS.png) is written beside RUNS.csv. The grid format is in
`drake_carry/scenarios/grid.py`; an example in diagrams/sweeps/.
"""

from __future__ import annotations

import argparse
import functools
from pathlib import Path

from drake_carry.commands.common import add_data_argument, add_engine_arguments, dataset, engine
from drake_carry.commands.runs import run_spec
from drake_carry.report.sweep import write_sweep_summary
from drake_carry.scenarios.grid import load_grid
from drake_carry.sweep.rows import ERROR, RunSpec
from drake_carry.sweep.sweep import run_sweep


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("grid", metavar="GRID.yaml",
                        help="scenario: NAME and grid: {dotted.setting: [values, ...]} "
                             "(trajectory: [all] is every trajectory of the data)")
    parser.add_argument("--out", required=True, metavar="RUNS.csv",
                        help="the runs' rows (appended; an existing file is resumed); the "
                             "summary .md and .png are written beside it")
    add_engine_arguments(parser, "runs")
    add_data_argument(parser)
    parser.add_argument("--quiet", action="store_true", help="no progress bar")


def run(args: argparse.Namespace) -> tuple[dict, str]:
    grid = load_grid(args.grid, dataset(args))
    specs = [RunSpec(grid.scenario, overrides) for overrides in grid.runs]
    with engine(args) as runs:
        result = run_sweep(functools.partial(run_spec, data=args.data), specs, runs,
                           args.out, progress=not args.quiet,
                           description=f"sweep {grid.scenario}")
        workers = runs.workers
    summary = write_sweep_summary(result.rows, list(grid.axes), grid.scenario, Path(args.out))
    failed = sum(bool(row[ERROR]) for row in result.rows)
    report = {"scenario": grid.scenario, "runs": len(specs), "computed": result.computed,
              "failed": failed, "falls": sum(row.get("fell") is True for row in result.rows),
              "workers": workers, "out": args.out, **summary}
    text = (f"sweep {grid.scenario}: {len(specs)} runs ({result.computed} computed now, "
            f"{failed} failed) on {workers} workers; rows in {args.out}, summary in "
            f"{summary['summary']}, figure {summary['figure']}\n\n{summary['table']}")
    return report, text
