"""Running a `drake-carry` command in-process, as its command line would, for benchmarks."""

from __future__ import annotations

import argparse

DEFAULT_TRAJECTORIES = ("d2_p7_jaune_1", "d1_p4_gris_1", "d1_p6_jaune_2", "d3_p7_gris_2")


def trajectory_sweep(description: str, argv: list[str] | None) -> tuple[argparse.Namespace,
                                                                          list[str]]:
    """A sweep benchmark's arguments (`--all`: every mean trajectory, else four goals) and
    the trajectory names it runs."""
    from drake_carry.study.data import Dataset

    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--all", action="store_true", help="every mean trajectory")
    args = parser.parse_args(argv)
    return args, (Dataset().names() if args.all else list(DEFAULT_TRAJECTORIES))


def print_row(values) -> None:
    """One row of a sweep table, 14 characters a column."""
    print(" ".join(f"{str(v):>14}" for v in values), flush=True)
