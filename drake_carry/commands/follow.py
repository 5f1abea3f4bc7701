"""`drake-carry follow`: TALOS walks its partner's side of a replayed carriage, guided by
the table predictor (TrajectoryReplay -> TablePredictor -> RobotPathAdapter -> NMPC WPG ->
whole-body controller -> plant)."""

import argparse
from pathlib import Path

import numpy as np

from drake_carry.commands.common import (
    add_replay_size,
    add_replayed_role_arguments,
    dataset,
    replayed_role,
)
from drake_carry.files import write_csv
from drake_carry.scenarios import runner
from drake_carry.scenarios.follow import (
    FollowScenario,
    FollowTraces,
    build_follow_diagram,
    follow_report,
    follow_traces,
    save_follow_plot,
)

CSV_COLUMNS = ("t", "table_x", "table_y", "table_theta", "partner_x", "partner_y",
               "grip_x", "grip_y", "com_x", "com_y", "com_z", "lf_x", "lf_y", "rf_x", "rf_y")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_replayed_role_arguments(parser, "follow")
    parser.add_argument("--csv", help=f"write {', '.join(CSV_COLUMNS)} at 1 kHz here")
    parser.add_argument("--plots", help="write follow.png (top view of the run) in this folder")


def _write_csv(target: str, t: np.ndarray, traces: FollowTraces) -> None:
    soles = traces.kinematics.soles
    table = np.column_stack([t, traces.table, traces.partner, traces.grip, traces.kinematics.com,
                             soles[0, :, :2], soles[1, :, :2]])
    write_csv(target, CSV_COLUMNS, table)


def run(args: argparse.Namespace) -> tuple[dict, str]:
    scenario = replayed_role(args, FollowScenario, "follow").validate()
    sim, moved = build_follow_diagram(scenario, dataset(args), html=args.html is not None)
    result = runner.run(sim, sim.duration_s, args.html, view=runner.path_view("table_pose"),
                      progress=not args.quiet)
    traces = follow_traces(scenario, moved, result)
    report = follow_report(scenario, sim, result, traces)
    if args.csv:
        _write_csv(args.csv, result.t, traces)
    if args.plots:
        save_follow_plot(Path(args.plots) / "follow.png", scenario, report, traces, result)
    add_replay_size(args, report, result)
    text = (f"follow {scenario.trajectory} as subject {scenario.robot_side} "
            f"(N0={scenario.n0}, N_OC={scenario.n_oc}): "
            f"{'FELL' if result.fell else 'stayed up'}, {report['distance_m']:.2f} m in "
            f"{report['steps']} steps; gap to its grip spot "
            f"{report['grip_gap_rmse_m']:.2f} m RMSE, "
            f"{report['grip_gap_max_m']:.2f} m max, {report['grip_gap_final_m']:.2f} m at the end "
            f"(to the subject {report['partner_gap_rmse_m']:.2f} m RMSE); "
            f"{report['predictor_failures']} predictor and {report['qp_failures']} QP failures; "
            f"real-time factor {report['realtime_factor']:.2f}")
    return report, text
