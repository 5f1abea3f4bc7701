"""`drake-carry carry`: TALOS and a simulated human carry the table; TALOS walks where
its table predictor says the table is going, the human leads along a replayed carriage."""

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
from drake_carry.scenarios.carry import (
    CarryScenario,
    build_carry_diagram,
    carry_report,
    hand_forces,
    save_carry_plot,
)

LOG_COLUMNS = ("t", "table_x", "table_y", "table_theta", "table_height", "target_x",
               "target_y", "target_theta", "human_fx", "human_fy", "human_fz", "pelvis_z",
               "hands_fx", "hands_fy", "hands_fz", "lead_vx", "lead_vy")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_replayed_role_arguments(parser, "carry")
    parser.add_argument("--goal", type=float, nargs=3, metavar=("X", "Y", "THETA"),
                        help="the human leads the table along the OC model's path to this "
                             "pose (world frame; TALOS starts at the origin facing +x) "
                             "instead of replaying --trajectory")
    parser.add_argument("--human-force", type=float,
                        help="the human's horizontal force limit, N (default 40)")
    parser.add_argument("--no-yield", action="store_true",
                        help="TALOS ignores the force it feels and follows the table's "
                             "motion only, as the paper's robot (default: it yields to it)")
    parser.add_argument("--log", help=f"write {', '.join(LOG_COLUMNS)} at 1 kHz here")
    parser.add_argument("--plots", help="write carry.png (table path, human force) here")


def _scenario(args: argparse.Namespace) -> CarryScenario:
    return replayed_role(args, CarryScenario, "carry", {
        "partner.max_force_n": args.human_force,
        "goal": None if args.goal is None else list(args.goal),
        "yield_to_force": False if args.no_yield else None,
    }).validate()


def run(args: argparse.Namespace) -> tuple[dict, str]:
    scenario = _scenario(args)
    sim, replayed, _ = build_carry_diagram(scenario, dataset(args), html=args.html is not None)
    result = runner.run(sim, sim.duration_s, args.html, view=runner.path_view("table_pose"),
                      progress=not args.quiet)
    report = carry_report(scenario, sim, result, replayed)
    if args.log:
        r = result.signals
        hands = hand_forces(result).sum(axis=0)
        lead = r.get("lead_velocity", np.zeros((2, len(result.t))))
        write_csv(args.log, LOG_COLUMNS, np.column_stack([
            result.t, r["table_pose"].T, r["human_grip"][2], r["table_target"].T,
            r["human_force"].T, result.pelvis_z, hands.T, lead.T]))
    if args.plots:
        save_carry_plot(Path(args.plots) / "carry.png", scenario, report, result)
    add_replay_size(args, report, result)
    text = (f"carry {report['trajectory']}, TALOS at subject {scenario.robot_side}'s end, human "
            f"force <= {scenario.partner.max_force_n:g} N: "
            f"{'FELL' if report['fell'] else 'stayed up'}; table moved at "
            f"{report['table_speed_mean_mps']:.2f} m/s, {report['table_lag_rmse_m']:.2f} m RMSE "
            f"behind the replay, {report['table_goal_error_m']:.2f} m / "
            f"{report['table_goal_error_rad']:.2f} rad from its goal; height "
            f"{report['table_height_mean_m']:.2f} m; TALOS's hands carried "
            f"{report['hand_vertical_force_mean_n']:.0f} N and felt "
            f"{report['hand_horizontal_force_mean_n']:.0f} N horizontally"
            f"{'' if scenario.yield_to_force else ' (not yielding)'}; "
            f"{report['qp_failures']} QP and "
            f"{report['predictor_failures']} predictor failures; real-time factor "
            f"{report['realtime_factor']:.2f}")
    return report, text
