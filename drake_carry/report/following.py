"""Report sections: TALOS following a replayed carriage, and carrying the table with a
simulated human, both led by the table predictor."""

from __future__ import annotations

from drake_carry.report.page import ReportContext, Section, markdown_table
from drake_carry.scenarios import runner
from drake_carry.scenarios.carry import CarryScenario, run_carry, save_carry_plot
from drake_carry.scenarios.follow import (
    FollowScenario,
    build_follow_diagram,
    follow_report,
    follow_traces,
    save_follow_plot,
)
from drake_carry.scenarios.settings import load_scenario


def section_follow(context: ReportContext) -> Section:
    """`drake-carry follow` on one trajectory (about 20 s of simulation); full only."""
    if context.quick:
        return Section("Skipped in --quick (about 20 s of simulation).", {"skipped": "quick"})
    follow = load_scenario(FollowScenario, "follow").validate()  # as `drake-carry follow` runs
    sim, moved = build_follow_diagram(follow, context.data)
    result = runner.run(sim, sim.duration_s)
    traces = follow_traces(follow, moved, result)
    metrics = follow_report(follow, sim, result, traces)
    figure = save_follow_plot(context.out / f"follow_{follow.trajectory}.png", follow, metrics,
                              traces, result)
    rows = [("fell", metrics["fell"]),
            ("grip gap RMSE / max / at the end (m)",
             f"{metrics['grip_gap_rmse_m']:.2f} / {metrics['grip_gap_max_m']:.2f} / "
             f"{metrics['grip_gap_final_m']:.2f}"),
            ("gap to the replaced subject, RMSE (m)", metrics["partner_gap_rmse_m"]),
            ("best 2 s CoM speed (m/s)", metrics["sustained_speed_mps"]),
            ("steps", metrics["steps"]), ("QP / predictor failures",
                                          f"{metrics['qp_failures']} / "
                                          f"{metrics['predictor_failures']}"),
            ("prediction update median (ms)", metrics["prediction_ms_median"]),
            ("real-time factor", metrics["realtime_factor"])]
    text = (f"`drake-carry follow --trajectory {follow.trajectory} --robot-side "
            f"{follow.robot_side}`: TALOS takes subject {follow.robot_side}'s place; the table "
            f"predictor (N0 = {follow.n0}, N_OC = {follow.n_oc}) fits the replayed table and the "
            f"NMPC generator ({follow.walking_config} timing) walks the prediction moved to the "
            "subject's grip (no physical table yet). The paper's robot followed at 0.2 m/s at "
            "most; these humans carried the table at up to 0.8 m/s.")
    return Section(f"{text}\n\n{markdown_table(['metric', 'value'], rows)}\n\n"
                   f"![follow]({figure.name})", metrics)


def section_carry(context: ReportContext) -> Section:
    """`drake-carry carry` on one trajectory (about 25 s of simulation); full only."""
    if context.quick:
        return Section("Skipped in --quick (about 25 s of simulation).", {"skipped": "quick"})
    carry = load_scenario(CarryScenario, "carry").validate()  # as `drake-carry carry` runs
    metrics, result = run_carry(carry, context.data)
    figure = save_carry_plot(context.out / f"carry_{carry.trajectory}.png", carry, metrics,
                             result)
    rows = [("fell", metrics["fell"]),
            ("phases", " > ".join(p["name"] for p in metrics["phases"])),
            ("lifted / released", f"{metrics['lifted']} / {metrics['released']}"),
            ("grasp spots' height while carried, mean (m)", metrics["table_height_mean_m"]),
            ("lowest leg above the floor while carried (m)", metrics["table_clearance_min_m"]),
            ("table tilt while carried, max (rad)", metrics["table_tilt_max_rad"]),
            ("table speed while carried, mean (m/s)", metrics["table_speed_mean_mps"]),
            ("the humans' speed on the replay, mean (m/s)", metrics["replay_speed_mean_mps"]),
            ("table behind the replay, RMSE (m)", metrics["table_lag_rmse_m"]),
            ("set down from the goal (m / rad)",
             f"{_number(metrics['set_down_error_m'])} / "
             f"{_number(metrics['set_down_error_rad'])}"),
            ("TALOS's hands, vertical force mean (N)", metrics["hand_vertical_force_mean_n"]),
            ("human's horizontal force mean (N)", metrics["human_force_mean_n"]),
            ("QP / predictor failures",
             f"{metrics['qp_failures']} / {metrics['predictor_failures']}"),
            ("real-time factor", metrics["realtime_factor"])]
    text = (f"`drake-carry carry --trajectory {carry.trajectory} --robot-side "
            f"{carry.robot_side}`: the 20.7 kg table stands on the floor in front of TALOS; "
            "TALOS and a two-handed spring-damper human grasp it, lift it to the paper's "
            f"z_ref = {carry.handling.carry_height_m:g} m, carry it (the human leads along the "
            f"replayed carriage with at most {carry.partner.max_force_n:g} N per hand, TALOS "
            "walks where its table predictor says the table is going and yields to the pull "
            "and the turn it feels), set it down and let go. No helper force; the paper's "
            "Gazebo robot needed two fake 15 N forces to lift it and carried it at 0.2 m/s at "
            "most.")
    return Section(f"{text}\n\n{markdown_table(['metric', 'value'], rows)}\n\n"
                   f"![carry]({figure.name})", metrics)


def _number(value: float | None) -> str:
    return "n/a" if value is None else f"{value:.2f}"
