"""`drake-carry generate`: one OC table trajectory from a start to a goal."""

from __future__ import annotations

import argparse

import numpy as np

from drake_carry.commands.common import add_weights_argument, weights
from drake_carry.errors import CommandFailed
from drake_carry.files import atomic_write
from drake_carry.geometry import wrap_angle
from drake_carry.table_model.generation import TRIPS, TrajectoryGenerator, validate_pose

CSV_COLUMNS = ("t", "x", "y", "theta", "v_f", "v_o", "omega")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--start", nargs=3, type=float, required=True, metavar=("X", "Y", "TH"))
    parser.add_argument("--goal", nargs=3, type=float, required=True, metavar=("X", "Y", "TH"))
    add_weights_argument(parser)
    parser.add_argument("--trip", choices=TRIPS, default="forward",
                        help="forward: to a goal; return: back to where the carriage began "
                             "(quicker with weights that price it, gamma g5)")
    parser.add_argument("--csv", help="write t, x, y, theta, v_f, v_o, omega per node of the "
                                      "motion (t from the start of the first rest)")


def run(args: argparse.Namespace) -> tuple[dict, str]:
    start = validate_pose(args.start, "--start")
    goal = validate_pose(args.goal, "--goal")
    trajectory = TrajectoryGenerator(weights(args)).generate(start, goal, trip=args.trip)
    final = trajectory.final_pose
    report = {
        "success": trajectory.success, "t_final": trajectory.duration_s,
        "motion_s": trajectory.motion_s, "rest_s": list(trajectory.rest_s),
        "final_pose": final.tolist(), "solve_time_s": trajectory.solve_time_s,
        "iterations": trajectory.iterations,
        "goal_error_m": float(np.hypot(*(final[:2] - goal[:2]))),
        "goal_error_rad": float(abs(wrap_angle(final[2] - goal[2]))),
        "message": trajectory.message,
    }
    if not trajectory.success:
        raise CommandFailed(f"the OC solve did not converge ({trajectory.message})", report)
    if args.csv:
        with atomic_write(args.csv) as stream:
            stream.write(",".join(CSV_COLUMNS) + "\n")
            for t, state in zip(trajectory.rest_s[0] + trajectory.t, trajectory.states):
                stream.write(",".join(f"{v:.9g}" for v in (t, *state)) + "\n")
    rests = (f" (resting {trajectory.rest_s[0]:.2f} s before, {trajectory.rest_s[1]:.2f} s "
             "after)" if any(trajectory.rest_s) else "")
    text = (f"reached ({final[0]:.3f}, {final[1]:.3f}, {final[2]:.3f}) in "
            f"{trajectory.duration_s:.2f} s{rests}; solved in "
            f"{1e3 * trajectory.solve_time_s:.0f} ms ({trajectory.iterations} iterations)")
    return report, text
