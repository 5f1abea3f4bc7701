"""A figure in the style of the paper's Fig. 8: CoM, footsteps and reference path."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from drake_carry.files import save_figure
from drake_carry.walking.footsteps import sole_corners
from drake_carry.walking.plan import WalkPlan

MIN_SPAN_M = 1.0  # a straight walk still gets a readable height


def _pad_to_min_span(ax, points: np.ndarray, span: float) -> None:
    """Axis limits around `points` (n, 2), each axis at least `span` wide."""
    low, high = points.min(axis=0) - 0.25, points.max(axis=0) + 0.25
    centre, half = (low + high) / 2, np.maximum((high - low) / 2, span / 2)
    ax.set_xlim(centre[0] - half[0], centre[0] + half[0])
    ax.set_ylim(centre[1] - half[1], centre[1] + half[1])


def plot_walk(plan: WalkPlan, target: str | Path, at_time: float | None = None) -> Path:
    """Reference (purple), CoM (red) and ZMP (thin), footsteps as sole rectangles at
    `at_time` (default mid-walk): past in grey, current support in red, future in
    green (initial feet count as past once lifted)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Polygon

    c = plan.config
    if at_time is None:
        at_time = 0.5 * plan.t[-1]
    fig, ax = plt.subplots(figsize=(7, 6))
    ref_t = np.linspace(plan.reference.start_time, plan.reference.end_time, 400)
    ref = np.array([plan.reference.pose(t) for t in ref_t])
    ax.plot(ref[:, 0], ref[:, 1], color="purple", lw=2, label="reference path")
    ax.plot(plan.com[:, 0, 0], plan.com[:, 0, 1], color="red", lw=1.5, label="CoM")
    ax.plot(plan.zmp[:, 0], plan.zmp[:, 1], color="k", lw=0.8, ls="--", alpha=0.7, label="ZMP")
    i = min(int(round(at_time * 1000)), len(plan.t) - 1)
    current = {(side, *np.round(plan.feet[side][i, 0, [0, 1]], 6))
               for side in ("left", "right") if plan.contact[side][i]}
    labelled = set()
    for step in plan.footsteps:
        key = (step.side, round(step.x, 6), round(step.y, 6))
        if key in current:
            color, label = "red", "current support"
        elif step.touchdown_s > at_time:
            color, label = "green", "future steps"
        else:
            color, label = "grey", "past steps"
        ax.add_patch(Polygon(sole_corners(step, c.sole_length_m, c.sole_width_m),
                             closed=True, fill=False, edgecolor=color,
                             label=None if label in labelled else label))
        labelled.add(label)
    _pad_to_min_span(ax, np.vstack([ref[:, :2], plan.com[:, 0, :2]]), MIN_SPAN_M)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"walking plan: T = {c.period_s} s, N = {c.horizon}, "
                 f"step {c.step_duration_s} s; footsteps at t = {at_time:.1f} s")
    ax.legend(loc="center left", bbox_to_anchor=(1.02, 0.5), fontsize=8)
    ax.grid(alpha=0.3)
    return save_figure(fig, target)
