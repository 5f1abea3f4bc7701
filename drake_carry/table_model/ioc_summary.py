"""Summaries of an IOC run: the fitted and the paper's weights compared on every
trajectory, and the cross-validation folds, plain and nested."""

from __future__ import annotations

import numpy as np

from drake_carry.table_model.comparison import Comparison, summarise
from drake_carry.table_model.ioc import FoldResult
from drake_carry.table_model.ioc_nested import NestedFold, Selection, candidate_name


def comparison_means(comparisons: list[Comparison]) -> dict:
    """Mean distances and duration errors of generated against measured paths, and the
    number of failed generations."""
    summary = summarise(comparisons)
    keys = ("d_xy_mean", "d_theta_mean", "d_xy_time_mean", "duration_error_mean",
            "duration_abs_error_max")
    means = {key: summary[key] for key in keys}
    means["duration_abs_error_mean"] = float(np.mean([abs(c.duration_error)
                                                      for c in comparisons]))
    means["failures"] = sum(not c.generated.success for c in comparisons)
    return means


def comparison_rows(paper: list[Comparison], fitted: list[Comparison]) -> list[dict]:
    """One row per trajectory: distances and durations with the paper's and the fitted
    weights side by side."""
    rows = []
    for before, after in zip(paper, fitted):
        row = {"trajectory": after.measured.name, "human_duration_s": after.measured.duration_s}
        for label, c in (("paper", before), ("fitted", after)):
            row.update({f"d_xy_{label}": c.d_xy, f"d_theta_{label}": c.d_theta,
                        f"d_xy_time_{label}": c.d_xy_time,
                        f"duration_s_{label}": c.generated.duration_s,
                        f"duration_error_{label}": c.duration_error,
                        f"success_{label}": c.generated.success})
        rows.append(row)
    return rows


def fold_row(result: FoldResult) -> dict:
    """A cross-validation fold: the left-out goal, its weights and their means on it."""
    return {"goal": result.goal, **result.fit.weights.as_dict(),
            **comparison_means(result.left_out),
            "evaluations": result.fit.evaluations}


def cross_validation_summary(folds: list[FoldResult]) -> dict:
    """Every fold's row and the means over the folds."""
    rows = [fold_row(f) for f in folds]
    keys = ("d_xy_mean", "d_theta_mean", "d_xy_time_mean", "duration_abs_error_mean")
    return {"folds": rows, **{key: float(np.mean([r[key] for r in rows])) for key in keys}}


def selection_summary(selection: Selection) -> dict:
    """The candidates' inner cross-validation errors and the one chosen."""
    return {"errors": {candidate_name(c): e for c, e in zip(selection.candidates,
                                                            selection.errors)},
            "chosen": selection.chosen_name}


NESTED_KEYS = ("d_xy", "d_theta", "d_xy_time", "duration_abs_error")


def nested_summary(folds: list[NestedFold], selection: Selection) -> dict:
    """Per outer fold the recipe chosen without its goal and its means on that goal; the
    means and standard deviations over the goals; the choice made on all the data."""
    rows = [{"goal": f.goal, "chosen": f.selection.chosen_name,
             "inner_errors": selection_summary(f.selection)["errors"],
             **f.selection.fit.weights.as_dict(), **comparison_means(f.left_out)}
            for f in folds]
    summary: dict = {"folds": rows, "selection": selection_summary(selection)}
    for key in NESTED_KEYS:
        values = np.array([r[f"{key}_mean"] for r in rows])
        summary[f"{key}_mean"] = float(values.mean())
        summary[f"{key}_std"] = float(values.std())
    return summary
