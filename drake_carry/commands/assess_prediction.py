"""`drake-carry assess-prediction`: the table predictor on every mean trajectory (Table I)."""

from __future__ import annotations

import argparse
from pathlib import Path

from drake_carry.commands.common import (
    add_data_argument,
    add_engine_arguments,
    add_weights_argument,
    dataset,
    engine,
    weights,
)
from drake_carry.errors import BadInput
from drake_carry.scenarios.prediction_assessment import (
    PAPER_TABLE_I,
    assess,
    prediction_window,
    table_i_markdown,
)
from drake_carry.viz.plots import plot_prediction


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--n0", type=int, required=True, help="measured poses fitted (N0)")
    parser.add_argument("--noc", type=int, required=True, help="nodes in all (N_OC > N0)")
    add_data_argument(parser)
    add_weights_argument(parser)
    parser.add_argument("--plots", help="folder for one Fig. 7-style PNG per trajectory")
    parser.add_argument("--table", action="store_true",
                        help="also run the paper's three rows; print them as a markdown table")
    add_engine_arguments(parser, "trajectories' replays")


def validate_sizes(n0: int, n_oc: int) -> None:
    if n0 < 2:
        raise BadInput(f"--n0 must be at least 2, got {n0}")
    if n_oc <= n0:
        raise BadInput(f"--noc must exceed --n0 (there must be a future to predict), "
                       f"got N0={n0}, N_OC={n_oc}")


def format_summary(report: dict) -> str:
    return (f"N0={report['n0']} N_OC={report['noc']}: {report['predictions']} predictions "
            f"on {report['trajectories']} trajectories, {report['failures']} failed solves\n"
            f"  d_xy      {report['d_xy_mean']:.3f} +- {report['d_xy_std']:.3f} m "
            f"(authors' way: overlap along the travel, along the path length)\n"
            f"  d_theta   {report['d_theta_mean']:.3f} +- {report['d_theta_std']:.3f} rad\n"
            f"  d_xy_span {report['d_xy_span_mean']:.3f} +- {report['d_xy_span_std']:.3f} m "
            f"(the prediction's time span, along the path length)\n"
            f"  d_xy_time {report['d_xy_time_mean']:.3f} +- {report['d_xy_time_std']:.3f} m "
            f"(the prediction's time span, point by point)\n"
            f"  d_pred    {report['d_pred_mean']:.3f} +- {report['d_pred_std']:.3f} m\n"
            f"  solve     {report['solve_ms_median']:.2f} ms median, "
            f"{report['solve_ms_p95']:.2f} ms p95")


def run(args: argparse.Namespace) -> tuple[dict, str]:
    validate_sizes(args.n0, args.noc)
    trajectories = dataset(args).trajectories()
    cost_weights = weights(args)
    with engine(args) as runs:
        report, scores, records = assess(trajectories, args.n0, args.noc, cost_weights, runs)
        rows = [dict(report) if (n0, n_oc) == (args.n0, args.noc)
                else assess(trajectories, n0, n_oc, cost_weights, runs)[0]
                for n0, n_oc in (PAPER_TABLE_I if args.table else ())]
    text = format_summary(report)
    if args.table:
        report["table"] = rows
        text += "\n\n" + table_i_markdown(rows)
    report["weights"] = cost_weights.as_dict()
    if args.plots:
        for trajectory in trajectories:
            fresh = [s for s in scores if s.trajectory == trajectory.name]
            if not fresh:
                continue
            middle = fresh[len(fresh) // 2]
            plot_prediction(
                Path(args.plots) / f"prediction_{trajectory.name}.png",
                f"{trajectory.name}, k={middle.sample}, N0={args.n0}, N_OC={args.noc}: d_xy "
                f"{middle.d_xy:.3f} m, d_theta {middle.d_theta:.3f} rad",
                trajectory.table, {"subject 1": trajectory.subject1,
                                   "subject 2": trajectory.subject2},
                [prediction_window(trajectory, records[trajectory.name], middle.sample,
                                   args.n0)])
        report["plots"] = str(Path(args.plots))
    return report, text
