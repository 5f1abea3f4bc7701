"""The `ioc --report` folder: figures of the fit and its text summary."""

from __future__ import annotations

from pathlib import Path

from drake_carry.files import atomic_write
from drake_carry.table_model.comparison import Comparison
from drake_carry.viz.plots import plot_paths


def write_fit_report(folder: Path, text: str, paper: list[Comparison],
                     fitted: list[Comparison]) -> None:
    """`drake-carry ioc --report`: the fitted against the paper's OC path on every
    trajectory (one PNG each) and the printed summary as report.txt, in `folder`."""
    for before, after in zip(paper, fitted):
        name = after.measured.name
        plot_paths(folder / f"{name}.png",
                   f"{name}: d_xy {before.d_xy:.3f} -> {after.d_xy:.3f} m, "
                   f"d_theta {before.d_theta:.3f} -> {after.d_theta:.3f} rad",
                   after.measured.table,
                   {"OC, paper weights": before.generated.poses,
                    "OC, fitted weights": after.generated.poses})
    with atomic_write(folder / "report.txt") as stream:
        stream.write(text + "\n")
