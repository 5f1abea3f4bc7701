"""`drake-carry walk`: TALOS walking a named path: NMPC walking pattern generator ->
whole-body controller -> simulated plant, until the walk is over."""

import argparse

import pandas as pd

from drake_carry.commands.common import add_replay_size, add_scenario_arguments, scenario_from
from drake_carry.files import atomic_write
from drake_carry.scenarios import runner, walk_metrics
from drake_carry.scenarios.walk import (
    GENERATORS,
    WALK_PATHS,
    WalkScenario,
    build_walk_diagram,
    walk_report,
)

CSV_COLUMNS = ["t", "com_x", "com_y", "com_z", "com_ref_x", "com_ref_y", "com_ref_z",
               "lf_x", "lf_y", "rf_x", "rf_y", "lf_fz", "rf_fz", "pelvis_z"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_scenario_arguments(parser, "walk")
    parser.add_argument("--path", choices=WALK_PATHS, help="the path (default: diagrams/walk.yaml)")
    parser.add_argument("--speed", type=float, help="walking speed, m/s")
    parser.add_argument("--distance", type=float, help="distance along the path, m")
    parser.add_argument("--generator", choices=GENERATORS, default=None,
                        help="nmpc: the NMPC walking pattern generator (default); fixed: the "
                             "stand-in ZmpPlanner walker over fixed footsteps")
    parser.add_argument("--config", default=None,
                        help="NMPC walking config: fast (T=0.1 s, default), paper (T=0.3 s) "
                             "or a YAML file")
    parser.add_argument("--csv", help=f"write {', '.join(CSV_COLUMNS)} at 1 kHz here")


def run(args: argparse.Namespace) -> tuple[dict, str]:
    scenario = scenario_from(args, WalkScenario, "walk", {
        "path": args.path, "speed_mps": args.speed, "distance_m": args.distance,
        "generator": args.generator, "walking_config": args.config}).validate()
    sim = build_walk_diagram(scenario, html=args.html is not None, foot_forces=args.csv is not None)
    result = runner.run(sim, sim.duration_s, args.html, view=runner.path_view("com_reference"),
                      progress=not args.quiet)
    kin = walk_metrics.kinematics(result.state)
    report = walk_report(scenario, sim, result, kin)
    if args.csv:
        reference = result.signals["com_reference"][:3]
        columns = [result.t, *kin.com.T, *reference, *kin.soles[0, :, :2].T, *kin.soles[1, :, :2].T,
                   *result.foot_fz, result.pelvis_z]
        with atomic_write(args.csv) as stream:
            pd.DataFrame(dict(zip(CSV_COLUMNS, columns))).to_csv(stream, index=False)
    add_replay_size(args, report, result)
    text = (
        f"walk {scenario.path} at {scenario.speed_mps:g} m/s: "
        f"{'FELL' if result.fell else 'stayed up'}, "
        f"{report['distance_m']:.2f} m in {report['steps']} steps "
        f"({report['mean_speed_mps']:.2f} m/s mean, "
        f"{report['sustained_speed_mps']:.2f} over 2 s), "
        f"CoM RMSE {report['com_tracking_rmse_m'] * 100:.2f} cm, "
        f"worst landing {report['foot_landing_error_max_m'] * 100:.2f} cm, "
        f"{result.qp_failures} QP failures, "
        f"controller tick {result.wbc_ms_median:.3f} ms median, "
        f"real-time factor {result.realtime_factor:.2f}"
    )
    return report, text
