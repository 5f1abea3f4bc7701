"""`drake-carry compare`: the OC model against every measured mean trajectory."""

from __future__ import annotations

import argparse
from pathlib import Path

from drake_carry.commands.common import add_data_argument, add_weights_argument, dataset, weights
from drake_carry.errors import CommandFailed
from drake_carry.table_model.comparison import compare_one, summarise
from drake_carry.table_model.generation import TrajectoryGenerator
from drake_carry.viz.plots import plot_paths


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_data_argument(parser)
    add_weights_argument(parser)
    parser.add_argument("--plots", help="folder for one Fig. 4-style PNG per goal")


def format_table(summary: dict) -> str:
    header = (f"{'trajectory':<16}{'d_xy (m)':>10}{'d_theta (rad)':>15}{'d_xy_time (m)':>15}"
              f"{'T (s)':>8}{'human T (s)':>13}")
    lines = [header]
    for row in summary["rows"]:
        lines.append(f"{row['trajectory']:<16}{row['d_xy']:>10.3f}{row['d_theta']:>15.3f}"
                     f"{row['d_xy_time']:>15.3f}{row['duration_s']:>8.2f}"
                     f"{row['human_duration_s']:>13.2f}")
    lines.append(f"{'mean':<16}{summary['d_xy_mean']:>10.3f}{summary['d_theta_mean']:>15.3f}"
                 f"{summary['d_xy_time_mean']:>15.3f}")
    return "\n".join(lines)


def run(args: argparse.Namespace) -> tuple[dict, str]:
    data = dataset(args)
    cost_weights = weights(args)
    trajectories = data.trajectories()
    generator = TrajectoryGenerator(cost_weights)
    comparisons = [compare_one(generator, measured) for measured in trajectories]
    summary = summarise(comparisons)
    summary["weights"] = cost_weights.as_dict()
    if not summary["all_succeeded"]:
        failed = [row["trajectory"] for row in summary["rows"] if not row["success"]]
        raise CommandFailed(f"OC solve failed for {', '.join(failed)}", summary)
    if args.plots:
        goals = sorted({c.measured.goal for c in comparisons})
        for goal in goals:
            for c in (c for c in comparisons if c.measured.goal == goal):
                plot_paths(Path(args.plots) / f"{c.measured.name}.png",
                           f"{c.measured.name}: d_xy {c.d_xy:.3f} m, d_theta {c.d_theta:.3f} rad",
                           c.measured.table, {f"OC ({args.weights} weights)": c.generated.poses},
                           {"subject 1": c.measured.subject1, "subject 2": c.measured.subject2})
        summary["plots"] = str(Path(args.plots))
    return summary, format_table(summary)
