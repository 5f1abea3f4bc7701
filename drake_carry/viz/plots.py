"""Figures in the style of the paper's (matplotlib, headless)."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from drake_carry.files import save_figure  # noqa: E402


def heading_arrows(ax, poses: np.ndarray, color: str, count: int = 12, length: float = 0.25
                   ) -> None:
    """Arrows along a path showing the heading theta at `count` evenly timed samples."""
    index = np.linspace(0, len(poses) - 1, count).astype(int)
    x, y, theta = poses[index, 0], poses[index, 1], poses[index, 2]
    ax.quiver(x, y, length * np.cos(theta), length * np.sin(theta), color=color,
              angles="xy", scale_units="xy", scale=1.0, width=0.004)


def plot_paths(path: str | os.PathLike, title: str, measured: np.ndarray,
               generated: dict[str, np.ndarray], subjects: dict[str, np.ndarray] | None = None
               ) -> Path:
    """Fig. 4 style: the measured mean table path against generated ones, with headings."""
    fig, ax = plt.subplots(figsize=(6, 5))
    ax.plot(measured[:, 0], measured[:, 1], color="green", lw=3, label="measured mean")
    heading_arrows(ax, measured, "green")
    colors = ["red", "purple", "orange", "blue"]
    for (label, poses), color in zip(generated.items(), colors):
        ax.plot(poses[:, 0], poses[:, 1], color=color, lw=1.5, label=label)
        heading_arrows(ax, poses, color)
    for label, poses in (subjects or {}).items():
        ax.plot(poses[:, 0], poses[:, 1], color="grey", lw=0.8, ls="--", label=label)
    return _save_plan_view(fig, ax, title, path)


def _save_plan_view(fig, ax, title: str, path: str | os.PathLike) -> Path:
    """Label a top view of paths in metres, equal axes, and save it."""
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title)
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return save_figure(fig, path)


def plot_prediction(path: str | os.PathLike, title: str, measured: np.ndarray,
                    subjects: dict[str, np.ndarray],
                    windows: Sequence[tuple[np.ndarray, np.ndarray]]) -> Path:
    """Fig. 7 style: measured paths in green and, for each (past, predicted) window of
    `windows` (one per prediction instant), the fitted past poses in yellow and the
    predicted path in purple."""
    fig, ax = plt.subplots(figsize=(6, 5))
    ax.plot(measured[:, 0], measured[:, 1], color="green", lw=2, label="table (measured)")
    for label, poses in subjects.items():
        ax.plot(poses[:, 0], poses[:, 1], color="green", lw=0.8, ls="--", label=label)
    for index, (past, predicted) in enumerate(windows):
        first = index == 0
        ax.plot(past[:, 0], past[:, 1], color="gold", lw=4,
                label=f"past {len(past)} poses" if first else None)
        ax.plot(predicted[:, 0], predicted[:, 1], color="purple", lw=2,
                label="prediction" if first else None)
        heading_arrows(ax, predicted, "purple", count=6)
        ax.plot(*predicted[[0, -1], :2].T, color="purple", lw=0.8, ls=":",
                label="d_pred" if first else None)
    return _save_plan_view(fig, ax, title, path)


def plot_follow(path: str | os.PathLike, title: str, table: np.ndarray, partner: np.ndarray,
                grip: np.ndarray, com: np.ndarray, footsteps: np.ndarray) -> Path:
    """Top view of a follow run: the replayed table (green, heading arrows), the subject
    the robot replaces (dashed), the robot's grip spot (orange), its CoM (red) and
    footsteps (dots)."""
    fig, ax = plt.subplots(figsize=(6, 5))
    ax.plot(table[:, 0], table[:, 1], color="green", lw=2, label="table (replayed)")
    heading_arrows(ax, table, "green", count=8)
    ax.plot(partner[:, 0], partner[:, 1], color="grey", lw=1, ls="--", label="replaced subject")
    ax.plot(grip[:, 0], grip[:, 1], color="orange", lw=1.5, label="grip spot beside the table")
    ax.plot(com[:, 0], com[:, 1], color="red", lw=1.5, label="TALOS CoM (simulated)")
    if len(footsteps):
        ax.plot(footsteps[:, 0], footsteps[:, 1], "k.", ms=4, label="footsteps")
    return _save_plan_view(fig, ax, title, path)


def plot_carry(path: str | os.PathLike, title: str, t: np.ndarray, table: np.ndarray,
               target: np.ndarray, force: np.ndarray,
               phases: Sequence[tuple[str, float, float]] = ()) -> Path:
    """A carry run: top view of the simulated table (green) against the replayed path the
    human leads along (grey), and the human's force over time, its `phases` (name, start s,
    end s) shaded in turn and named above the axes."""
    fig, (top, forces) = plt.subplots(1, 2, figsize=(11, 4.5))
    top.plot(target[:, 0], target[:, 1], color="grey", lw=1, ls="--", label="replayed table")
    heading_arrows(top, target, "grey", count=8)
    top.plot(table[:, 0], table[:, 1], color="green", lw=2, label="simulated table")
    heading_arrows(top, table, "green", count=8)
    forces.plot(t, np.linalg.norm(force[:, :2], axis=1), color="purple", label="horizontal")
    forces.plot(t, force[:, 2], color="black", label="vertical")
    _shade_phases(forces, phases)
    forces.set_xlabel("t (s)")
    forces.set_ylabel("human force on the table (N)")
    forces.grid(alpha=0.3)
    forces.legend(fontsize=8)
    return _save_plan_view(fig, top, title, path)


def _shade_phases(ax, phases: Sequence[tuple[str, float, float]]) -> None:
    """Shade every other (name, start s, end s) span of `phases` on `ax`'s time axis and
    write each name above its span, over the axes."""
    for index, (name, start, end) in enumerate(phases):
        if index % 2 == 0:
            ax.axvspan(start, end, color="grey", alpha=0.15, lw=0)
        ax.text((start + end) / 2, 1.01, name, transform=ax.get_xaxis_transform(),
                ha="center", va="bottom", fontsize=7)
