"""A sweep's summary: its runs grouped by the settings that take more than one value
(averaged over the trajectories when `trajectory` is one of them), each group's count of
runs, failed runs and falls, and the means of the numeric metrics; Markdown and a figure."""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Sequence

import numpy as np
import pandas as pd

from drake_carry.files import atomic_write
from drake_carry.report.page import markdown_table
from drake_carry.sweep.rows import ERROR, KEY, RUN, VERSION
from drake_carry.viz.sweep_plots import plot_sweep

FIGURE_METRICS = 6  # panels of the figure: the first metrics that vary between runs
AVERAGED_AXIS = "trajectory"


def _metrics(table: pd.DataFrame, fixed: set[str]) -> dict[str, pd.Series]:
    """The numeric, non-boolean columns of `table` outside `fixed`, as floats."""
    numeric = {}
    for name in table.columns:
        values = table[name].dropna()
        if name in fixed or values.empty or any(isinstance(v, (bool, np.bool_)) for v in values):
            continue
        column = pd.to_numeric(table[name], errors="coerce")
        if column.notna().sum() == len(values):
            numeric[name] = column.astype(float)
    return numeric


def grouping(table: pd.DataFrame, axes: Sequence[str]) -> list[str]:
    """The axes that group the runs: those of more than one value, but the trajectory
    if any other varies."""
    varied = [a for a in axes if table[a].nunique() > 1] or list(axes)
    return [a for a in varied if a != AVERAGED_AXIS] or varied


@dataclass(frozen=True)
class SweepTable:
    """A sweep's groups: the Markdown table, the axes grouping the runs, each group's
    label (its values of them), and the figure's panels: the falls (if the runs report
    `fell`) and the means and standard deviations of the metrics that vary between runs
    (at most `FIGURE_METRICS`)."""

    markdown: str
    by: list[str]
    labels: list[str]
    means: dict[str, list[float]]
    spreads: dict[str, list[float]]


def summarise_sweep(rows: Sequence[dict[str, Any]], axes: Sequence[str]) -> SweepTable:
    """The runs grouped by the axes that vary (`grouping`), counted and averaged."""
    table = pd.DataFrame(list(rows))
    table[list(axes)] = table[list(axes)].map(
        lambda v: json.dumps(v) if isinstance(v, list) else v)
    by = grouping(table, axes)
    metrics = _metrics(table, {KEY, RUN, VERSION, ERROR, *axes})
    failed = table[ERROR].fillna("").astype(str) != ""
    fell = table["fell"].eq(True) if "fell" in table else pd.Series(False, index=table.index)
    header = [*by, "runs", "failed", "falls", *(f"{name} (mean)" for name in metrics)]
    shown = [name for name, column in metrics.items() if column.nunique() > 1][:FIGURE_METRICS]
    panels = (["falls"] if "fell" in table else []) + shown
    result = SweepTable("", by, [], {name: [] for name in panels},
                        {name: [] for name in panels})
    lines = []
    for values, frame in table.groupby(by, sort=False, dropna=False):
        group = frame.index
        result.labels.append(", ".join(str(v) for v in values))
        lines.append([*values, len(group), int(failed[group].sum()), int(fell[group].sum()),
                      *(float(column[group].mean()) for column in metrics.values())])
        if "falls" in panels:
            result.means["falls"].append(float(fell[group].sum()))
            result.spreads["falls"].append(0.0)
        for name in shown:
            result.means[name].append(float(metrics[name][group].mean()))
            result.spreads[name].append(float(np.nan_to_num(metrics[name][group].std())))
    return dataclasses.replace(result, markdown=markdown_table(header, lines))


def write_sweep_summary(rows: Sequence[dict[str, Any]], axes: Sequence[str], scenario: str,
                        out: Path) -> dict[str, Any]:
    """`out` with the suffixes .md (the table) and .png (the figure) written beside it."""
    table = summarise_sweep(rows, axes)
    averaged = (" (means over the trajectories)"
                if AVERAGED_AXIS in axes and AVERAGED_AXIS not in table.by else "")
    text = (f"# Sweep of `{scenario}`: {len(rows)} runs over {', '.join(axes)}\n\n"
            f"Runs grouped by {', '.join(table.by)}{averaged}; rows in `{out.name}`.\n\n"
            f"{table.markdown}\n")
    summary = out.with_suffix(".md")
    with atomic_write(summary) as stream:
        stream.write(text)
    figure = plot_sweep(out.with_suffix(".png"), f"{scenario}: {len(rows)} runs",
                        ", ".join(table.by), table.labels, table.means, table.spreads)
    return {"summary": str(summary), "figure": str(figure), "table": table.markdown}
