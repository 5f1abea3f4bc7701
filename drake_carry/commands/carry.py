"""`drake-carry carry`: TALOS and a simulated human handle the table: they grasp it where it
stands, lift it, carry it (TALOS walks where its table predictor says the table is
going, the human leads along a replayed carriage or to a goal), set it down and let go."""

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
from drake_carry.handling.faults import FAULT_NAMES
from drake_carry.partner.human import PartnerGains
from drake_carry.scenarios import runner
from drake_carry.scenarios.carry import (
    LEADS,
    PREDICT_FROM,
    CarryScenario,
    build_carry_diagram,
    carry_report,
    draw_overlays,
    save_carry_plot,
)
from drake_carry.scenarios.carry_metrics import table_up
from drake_carry.scenarios.settings import DIAGRAMS_PACKAGE
from drake_carry.yaml_files import load_typed, resource_text, user_text

PARTNER_PRESETS = ("leading", "paper")
# The table's centre at the start (world frame), as `scenarios.carry.layout` places it.
TABLE_START_TEXT = "x = 0.81 m, y = 0"
LOG_COLUMNS = ("t", "phase", "table_x", "table_y", "table_theta", "table_z", "table_pitch",
               "table_roll", "target_x",
               "target_y", "target_theta",
               *(f"{who}_{hand}_f{axis}" for who in ("human", "robot")
                 for hand in ("left", "right") for axis in "xyz"),
               *(f"leg{k}_fz" for k in range(4)), "pelvis_z", "lead_vx", "lead_vy",
               "lead_wz", "faults_active")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_replayed_role_arguments(parser, "carry")
    parser.add_argument("--goal", type=float, nargs=3, metavar=("X", "Y", "DTHETA"),
                        help="the human leads the table along the OC model's path to this "
                             "pose instead of replaying --trajectory: its centre at (X, Y) in "
                             "the world frame (TALOS starts at the origin facing +x; the "
                             f"table starts in front of it, {TABLE_START_TEXT}) and its "
                             "heading turned by DTHETA rad (0: carried straight ahead keeps "
                             "its heading; e.g. --goal 3 0 0, --goal 3 1 1.57)")
    parser.add_argument("--partner", metavar="leading|paper|FILE.yaml",
                        help="the simulated human: 'leading' (the default: leads, carries "
                             "half the weight), 'paper' (Eq. 6 exactly) or a YAML file of "
                             "PartnerGains")
    parser.add_argument("--predict-from", choices=PREDICT_FROM,
                        help="what the predictor reads: the simulated table (default) or, as "
                             "in the paper's simulation, the replayed measured one")
    parser.add_argument("--human-force", type=float,
                        help="each human hand's horizontal force limit, N (default 20)")
    parser.add_argument("--lead", choices=LEADS,
                        help="what TALOS walks toward: 'predictor' (the default: its "
                             "prediction of the table's path, yielding to the force it "
                             "feels), 'reactive' (only where it is pulled), "
                             "'prediction-only' (the paper's robot: the prediction, not "
                             "the force) or 'oracle' (the replayed carriage's own future, "
                             "yielding: an upper bound, not a usable mode)")
    parser.add_argument("--fault", action="append", metavar="NAME@T",
                        help="inject a fault T s after the carry starts (repeatable; replaces "
                             "the scenario's list): " + ", ".join(FAULT_NAMES)
                             + "; sizes in the scenario YAML's fault_sizes")
    parser.add_argument("--log", help=f"write {', '.join(LOG_COLUMNS)} at 1 kHz here")
    parser.add_argument("--plots", help="write carry.png (table path, human force, phases) "
                                        "here")


def partner_gains(name_or_path: str) -> PartnerGains:
    """A preset of diagrams/partners/ or a user's YAML file of PartnerGains."""
    if name_or_path in PARTNER_PRESETS:
        text = resource_text(DIAGRAMS_PACKAGE, f"partners/{name_or_path}.yaml")
        return load_typed(PartnerGains, text, f"diagrams/partners/{name_or_path}.yaml")
    return load_typed(PartnerGains, user_text(name_or_path, "partner file"), name_or_path)


def _scenario(args: argparse.Namespace) -> CarryScenario:
    scenario = replayed_role(args, CarryScenario, "carry", {
        "goal": None if args.goal is None else list(args.goal),
        "lead": args.lead,
        "predict_from": args.predict_from,
        "faults": args.fault,
    })
    if args.partner is not None:
        scenario.partner = partner_gains(args.partner)
    if args.human_force is not None:
        scenario.partner.max_force_n = args.human_force
    return scenario.validate()


def _write_log(path: str, result: runner.RunResult) -> None:
    r, n = result.signals, len(result.t)
    robot = -r["hand_wrench"].reshape(2, 6, n)[:, 3:].reshape(6, n)  # TALOS's, on the table
    lead = r.get("lead_velocity", np.zeros((3, n)))
    faults = r["fault_active"].sum(axis=0) if "fault_active" in r else np.zeros(n)
    write_csv(path, LOG_COLUMNS, np.column_stack([
        result.t, r["phase"][0], r["table_pose"].T, r["table_state"][6],
        np.arcsin(np.clip(table_up(r["table_state"])[:2].T, -1.0, 1.0)), r["table_target"].T,
        r["human_forces"].T, robot.T, r["leg_forces"].T, result.pelvis_z, lead.T, faults]))


def run(args: argparse.Namespace) -> tuple[dict, str]:
    scenario = _scenario(args)
    sim, replayed, place = build_carry_diagram(scenario, dataset(args),
                                               html=args.html is not None)
    result = runner.run(sim, sim.duration_s, args.html, view=runner.path_view("table_pose"),
                        progress=not args.quiet, overlays=draw_overlays)
    report = carry_report(scenario, sim, result, replayed, place)
    if args.log:
        _write_log(args.log, result)
    if args.plots:
        save_carry_plot(Path(args.plots) / "carry.png", scenario, report, result)
    add_replay_size(args, report, result)
    return report, _summary(scenario, report)


def _summary(scenario: CarryScenario, report: dict) -> str:
    def number(key: str, form: str) -> str:
        return "n/a" if report[key] is None else format(report[key], form)

    phases = " > ".join(p["name"] for p in report["phases"])
    return (f"carry {report['trajectory']}, TALOS at subject {scenario.robot_side}'s end, "
            f"{scenario.partner.pull_toward}-led human, {scenario.lead} lead: {phases}; "
            f"{'FELL' if report['fell'] else 'stayed up'}; "
            f"lifted {report['lifted']} (clearance {number('table_clearance_min_m', '.2f')} m, "
            f"height {number('table_height_mean_m', '.2f')} m, tilt "
            f"{number('table_tilt_max_rad', '.3f')} rad); table at "
            f"{report['table_speed_mean_mps']:.2f} m/s, set down "
            f"{number('set_down_error_m', '.2f')} m / {number('set_down_error_rad', '.2f')} rad "
            f"from its goal, released {report['released']}; TALOS's hands carried "
            f"{number('hand_vertical_force_mean_n', '.0f')} N, the human pulled "
            f"{number('human_force_mean_n', '.0f')} N ({number('human_work_per_m_j', '.0f')} "
            f"J per metre of table travel); {report['qp_failures']} QP and "
            f"{report['predictor_failures']} predictor failures; real-time factor "
            f"{report['realtime_factor']:.2f}" + "".join(
                f"; {f['fault']}: {' > '.join(f['phases_after']) or 'never happened'}"
                for f in report["faults"])
            + (f"; TABLE DROPPED (floor {report['table_floor_speed_max_mps']:.1f} m/s, "
               f"toward TALOS {report['table_toward_robot_speed_max_mps']:.1f} m/s)"
               if report["table_dropped"] else ""))

