"""`drake-carry stand`: TALOS standing under the whole-body controller, optionally pushed."""

import argparse

import numpy as np

from drake_carry.commands.common import add_scenario_arguments, scenario_from
from drake_carry.scenarios import runner
from drake_carry.scenarios.stand import StandScenario, build_stand_diagram


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_scenario_arguments(parser, "stand")
    parser.add_argument("--duration", type=float, help="simulated seconds")
    parser.add_argument("--push", type=float,
                        help="pelvis push force, N (0: none), "
                             "for push_duration_s from push_start_s")


def run(args: argparse.Namespace) -> tuple[dict, str]:
    scenario = scenario_from(args, StandScenario, "stand", {
        "duration_s": args.duration, "push_force_n": args.push}).validate()
    sim = build_stand_diagram(scenario, html=args.html is not None)
    result = runner.run(sim, scenario.duration_s, args.html, progress=not args.quiet)
    drift = float(np.max(np.abs(result.pelvis_z - result.pelvis_z[0])))
    report = {
        "fell": result.fell,
        "duration_s": scenario.duration_s,
        "realtime_factor": result.realtime_factor,
        "wbc_ms_median": result.wbc_ms_median,
        "pelvis_height_drift_m": drift,
        "qp_failures": result.qp_failures,
        "qp_relaxed_ticks": result.qp_relaxed_ticks,
        "push_n": scenario.push_force_n,
    }
    if args.html:
        report["html"] = args.html
        report["html_bytes"] = result.html_bytes
    text = (
        f"stand {scenario.duration_s:g} s, push {scenario.push_force_n:g} N: "
        f"{'FELL' if result.fell else 'stayed up'}, pelvis drift {drift * 100:.2f} cm, "
        f"controller tick {result.wbc_ms_median:.3f} ms median, {result.qp_failures} failures, "
        f"real-time factor {result.realtime_factor:.2f}"
    )
    return report, text
