"""Sweep benchmarks: their arguments, their runs on the sweep engine, their tables."""

from __future__ import annotations

import argparse

from drake_carry.commands.runs import run_spec
from drake_carry.sweep.engine import engine_for
from drake_carry.sweep.rows import RunSpec
from drake_carry.sweep.sweep import run_sweep

DEFAULT_TRAJECTORIES = ("d2_p7_jaune_1", "d1_p4_gris_1", "d1_p6_jaune_2", "d3_p7_gris_2")


def sweep_parser(description: str) -> argparse.ArgumentParser:
    """A sweep benchmark's arguments: `--all` (every mean trajectory, else four goals) and
    where the runs go (`--workers`, `--scheduler`, as `drake-carry sweep`)."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--all", action="store_true", help="every mean trajectory")
    parser.add_argument("--workers", type=int, help="local processes (default: all cores)")
    parser.add_argument("--scheduler", help="a Dask scheduler, tcp://HOST:PORT")
    return parser


def trajectory_names(args: argparse.Namespace) -> list[str]:
    """The trajectories a sweep benchmark runs."""
    from drake_carry.study.data import Dataset

    return Dataset().names() if args.all else list(DEFAULT_TRAJECTORIES)


def sweep_rows(specs: list[RunSpec], workers: int | None = None, scheduler: str | None = None
               ) -> list[dict]:
    """The reports of the scenario runs `specs` (rows of `run_sweep`), in order."""
    with engine_for(workers, scheduler) as engine:
        return run_sweep(run_spec, specs, engine, progress=True).rows


def print_row(values) -> None:
    """One row of a sweep table, 14 characters a column."""
    print(" ".join(f"{str(v):>14}" for v in values), flush=True)
