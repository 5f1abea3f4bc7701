"""`drake-carry stand`: TALOS standing under the whole-body controller, optionally pushed."""

import argparse

import numpy as np

from drake_carry import runs
from drake_carry.errors import BadInput
from drake_carry.scenarios import StandScenario, build_stand_diagram, load_scenario


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--duration", type=float, help="simulated seconds (default from diagrams/stand.yaml)")
    parser.add_argument("--push", type=float, default=0.0, help="pelvis push force, N, for 0.2 s from t = 2 s")
    parser.add_argument("--html", help="write a self-contained Meshcat replay here")


def run(args: argparse.Namespace) -> tuple[dict, str]:
    scenario: StandScenario = load_scenario(StandScenario, "stand")
    if args.duration is not None:
        scenario.duration_s = args.duration
    scenario.push_force_n = args.push
    if not scenario.duration_s > 0:
        raise BadInput(f"--duration must be positive, got {scenario.duration_s}")
    if scenario.push_force_n and scenario.push_start_s >= scenario.duration_s:
        raise BadInput(f"--duration must exceed the push start ({scenario.push_start_s} s) to push")
    sim = build_stand_diagram(scenario, html=args.html is not None)
    result = runs.run(sim, scenario.duration_s, args.html)
    drift = float(np.max(np.abs(result.pelvis_z - result.pelvis_z[0])))
    report = {
        "fell": result.fell,
        "duration_s": scenario.duration_s,
        "realtime_factor": result.realtime_factor,
        "wbc_ms_median": result.wbc_ms_median,
        "pelvis_height_drift_m": drift,
        "qp_failures": result.qp_failures,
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
