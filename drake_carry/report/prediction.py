"""Report sections: the predictor's Table I beside the paper's, and a Fig. 7-style figure
of its predictions (paper Sec. II-C), run as `drake-carry assess-prediction` runs it."""

from __future__ import annotations

import numpy as np

from drake_carry.report.page import ReportContext, Section, markdown_table
from drake_carry.scenarios.prediction_assessment import (
    PAPER_TABLE_I,
    assess,
    prediction_window,
    table_i_markdown,
)
from drake_carry.study.data import MeanTrajectory
from drake_carry.table_model.weights import PAPER_WEIGHTS
from drake_carry.viz.plots import plot_prediction

FIGURE_SIZES = (50, 100)  # (N0, N_OC) of the paper's Fig. 7
FIGURE_INSTANTS = (0.2, 0.5, 0.8)  # where along the scored predictions the figure shows one


def section_table_i(context: ReportContext) -> Section:
    """Every (N0, N_OC) row of Table I on every mean path (quick: one row, one path)."""
    trajectories = context.data.trajectories()
    sizes = list(PAPER_TABLE_I)
    if context.quick:
        trajectories, sizes = trajectories[:1], [FIGURE_SIZES]
    rows = [assess(trajectories, n0, n_oc, PAPER_WEIGHTS, context.engine)[0]
            for n0, n_oc in sizes]
    text = (f"One prediction per sample (T_OC = the sample spacing) on {len(trajectories)} "
            "measured mean paths, with the paper's weights (Eq. 5); d_xy and d_theta the "
            "authors' way (overlap along the travel), d_xy_span over the prediction's time "
            "span, d_xy_time point by point. The paper's columns are its Table I "
            "(individual trials).")
    numbers = {f"N0={row['n0']},N_OC={row['noc']}": row for row in rows}
    return Section(text + "\n\n" + table_i_markdown(rows), numbers)


def chord_deviation(trajectory: MeanTrajectory) -> float:
    """The table's largest distance (m) from the straight line between its end positions."""
    xy = trajectory.table[:, :2] - trajectory.table[0, :2]
    chord = xy[-1] / max(float(np.linalg.norm(xy[-1])), 1e-9)
    return float(np.abs(xy[:, 0] * chord[1] - xy[:, 1] * chord[0]).max())


def most_curved(trajectories: list[MeanTrajectory]) -> MeanTrajectory:
    """The mean path that strays the furthest from its chord (the least straight)."""
    return max(trajectories, key=chord_deviation)


def section_prediction_figure(context: ReportContext) -> Section:
    """Predictions at a few instants of one trajectory over its measured paths."""
    trajectories = context.data.trajectories()
    trajectory = trajectories[0] if context.quick else most_curved(trajectories)
    n0, n_oc = FIGURE_SIZES
    _, scores, records = assess([trajectory], n0, n_oc, PAPER_WEIGHTS, context.engine)
    if not scores:
        return Section(f"Unavailable: no scored prediction on {trajectory.name}.",
                       {"unavailable": "no scored prediction"})
    shown = [scores[int(f * (len(scores) - 1))] for f in FIGURE_INSTANTS]
    windows = [prediction_window(trajectory, records[trajectory.name], s.sample, n0)
               for s in shown]
    figure = plot_prediction(
        context.out / f"prediction_{trajectory.name}.png",
        f"{trajectory.name}: predictions at {len(shown)} instants, N0={n0}, N_OC={n_oc}",
        trajectory.table, {"subject 1": trajectory.subject1, "subject 2": trajectory.subject2},
        windows)
    rows = [(s.sample, float(trajectory.t[s.sample]), s.d_xy, s.d_theta, s.d_pred)
            for s in shown]
    table = markdown_table(["sample k", "t (s)", "d_xy (m)", "d_theta (rad)", "d_pred (m)"], rows)
    numbers = {"trajectory": trajectory.name,
               "d_xy": [s.d_xy for s in shown], "d_pred": [s.d_pred for s in shown],
               "d_xy_mean_over_instants": float(np.mean([s.d_xy for s in shown]))}
    return Section(f"{trajectory.name}, N0={n0}, N_OC={n_oc} (the paper's Fig. 7 settings), "
                   f"paper weights.\n\n{table}\n\n![prediction]({figure.name})", numbers)
