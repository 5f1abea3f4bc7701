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
