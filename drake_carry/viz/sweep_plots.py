"""The figure of a sweep: one bar chart per metric, a bar per group of runs."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Mapping, Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from drake_carry.files import save_figure  # noqa: E402


def plot_sweep(path: str | os.PathLike, title: str, axes_label: str, groups: Sequence[str],
               means: Mapping[str, Sequence[float]], spreads: Mapping[str, Sequence[float]]
               ) -> Path:
    """Bars of each metric's mean per group (its standard deviation as error bars), one
    panel per metric, the groups labelled by their values of `axes_label`; a PNG at
    `path`."""
    count = max(len(means), 1)
    columns = min(count, 3)
    rows = int(np.ceil(count / columns))
    fig, axes = plt.subplots(rows, columns, figsize=(4.2 * columns, 3.2 * rows), squeeze=False)
    x = np.arange(len(groups))
    for ax, (name, values) in zip(axes.flat, means.items()):
        ax.bar(x, values, yerr=spreads[name], color="tab:blue", alpha=0.8, capsize=3)
        ax.set_title(name, fontsize=9)
        ax.set_xticks(x, groups, rotation=45, ha="right", fontsize=7)
        ax.set_xlabel(axes_label, fontsize=8)
        ax.grid(axis="y", alpha=0.3)
    for ax in list(axes.flat)[len(means):]:
        ax.axis("off")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return save_figure(fig, path)


def plot_distributions(path: str | os.PathLike, title: str, groups: Sequence[str],
                       values: Mapping[str, Sequence[Sequence[float]]]) -> Path:
    """One panel per metric of `values` (its name -> one sequence of run values per
    group): a box per group (median, quartiles, whiskers to 1.5 IQR) with every run as a
    dot; a PNG at `path`."""
    count = max(len(values), 1)
    fig, axes = plt.subplots(1, count, figsize=(4.2 * count, 3.4), squeeze=False)
    for ax, (name, per_group) in zip(axes.flat, values.items()):
        shown = [np.asarray([v for v in runs if v is not None and np.isfinite(v)], dtype=float)
                 for runs in per_group]
        ax.boxplot(shown, showfliers=False)
        for k, runs in enumerate(shown, start=1):
            ax.plot(np.full(len(runs), k) + np.linspace(-0.12, 0.12, len(runs)), runs, ".",
                    color="tab:blue", alpha=0.6, markersize=4)
        ax.set_xticks(np.arange(1, len(groups) + 1), groups, rotation=30, ha="right",
                      fontsize=8)
        ax.set_title(name, fontsize=9)
        ax.grid(axis="y", alpha=0.3)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return save_figure(fig, path)
