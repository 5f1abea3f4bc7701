"""`drake-carry walk-plan`: plan CoM and footsteps along a path with the NMPC WPG."""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np

from drake_carry.errors import BadInput
from drake_carry.files import write_csv
from drake_carry.walking import load_walking_config, path_from_csv, plan_walk, standard_path
from drake_carry.walking.plan import WalkPlan
from drake_carry.walking.plan_checks import summary
from drake_carry.walking.reference_paths import STANDARD_PATHS, retime_at_speed

CSV_COLUMNS = ("t", "com_x", "com_y", "com_z", "com_vx", "com_vy", "com_ax", "com_ay",
               "zmp_x", "zmp_y", "lf_x", "lf_y", "lf_z", "lf_theta", "rf_x", "rf_y", "rf_z",
               "rf_theta", "lf_contact", "rf_contact")
REPORT_KEYS = ("zmp_margin_min_m", "max_step_m", "com_end_error_m", "mean_speed_mps",
               "feet_crossed", "qp_failures", "nmpc_ms_median", "nmpc_ms_p95",
               "sole_length_m", "sole_width_m")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--path", required=True,
                        help=f"{'|'.join(STANDARD_PATHS)} or a CSV file with columns t,x,y,theta")
    parser.add_argument("--speed", type=float, default=None,
                        help="travel speed in m/s (required for the named paths; a file "
                             "keeps its own timing unless given)")
    parser.add_argument("--config", default="paper",
                        help="walking config: paper (T=0.3 s), fast (T=0.1 s) or a YAML file")
    parser.add_argument("--com-height", type=float, default=None,
                        help="LIPM CoM height in m (default: the config's)")
    parser.add_argument("--csv", help="write the 1 kHz plan to this CSV file")
    parser.add_argument("--plots", help="write walk_plan.png (Fig. 8 style) in this folder")


def _reference(args, config):
    if args.path in STANDARD_PATHS:
        if args.speed is None:
            raise BadInput("--speed is required with a named path")
        return standard_path(args.path, args.speed, config.initial_double_support_s)
    if not Path(args.path).is_file():
        raise BadInput(f"--path {args.path!r} is neither one of {', '.join(STANDARD_PATHS)} "
                       f"nor an existing file")
    path = path_from_csv(args.path)
    if args.speed is not None:
        path = retime_at_speed(path, args.speed, config.initial_double_support_s)
    return path


def _write_csv(plan: WalkPlan, target: str) -> None:
    lf, rf = plan.feet["left"][:, 0], plan.feet["right"][:, 0]
    table = np.column_stack([
        plan.t, plan.com[:, 0, :3], plan.com[:, 1, :2], plan.com[:, 2, :2], plan.zmp,
        lf, rf, plan.contact["left"], plan.contact["right"]])
    write_csv(target, CSV_COLUMNS, table)


def run(args: argparse.Namespace) -> tuple[dict, str]:
    config = load_walking_config(args.config)
    if args.com_height is not None:
        if not (math.isfinite(args.com_height) and args.com_height > 0):
            raise BadInput(f"--com-height must be positive, got {args.com_height}")
        config.com_height_m = args.com_height
    if args.speed is not None and not (math.isfinite(args.speed) and args.speed > 0):
        raise BadInput(f"--speed must be a positive number, got {args.speed}")
    reference = _reference(args, config)
    plan = plan_walk(reference, config)
    full = summary(plan)
    report = {key: full[key] for key in REPORT_KEYS}
    report.update({k: v for k, v in full.items() if k not in report})
    if args.csv:
        _write_csv(plan, args.csv)
    if args.plots:
        from drake_carry.viz.walking_plots import plot_walk

        plot_walk(plan, Path(args.plots) / "walk_plan.png")
    text = (f"walk-plan {args.path} at {full['reference_speed_mps']:.3f} m/s ({args.config}): "
            f"{full['footsteps'] - 2} steps, max {full['max_step_m']:.3f} m, "
            f"ZMP margin >= {full['zmp_margin_min_m'] * 1e3:.1f} mm, "
            f"CoM end error {full['com_end_error_m'] * 1e3:.1f} mm, "
            f"mean speed {full['mean_speed_mps']:.3f} m/s, "
            f"NMPC {full['nmpc_ms_median']:.2f} ms median / {full['nmpc_ms_p95']:.2f} ms p95")
    return report, text
