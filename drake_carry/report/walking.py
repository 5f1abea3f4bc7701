"""Report sections: the NMPC walking plan (paper Sec. III, Fig. 8) and TALOS's dynamic
walk under the whole-body controller, as `walk-plan` and `walk` run them."""

from __future__ import annotations

from drake_carry.report.page import ReportContext, Section, markdown_table
from drake_carry.scenarios import runner
from drake_carry.scenarios.settings import load_scenario
from drake_carry.scenarios.walk import WalkScenario, build_walk_diagram, walk_report
from drake_carry.scenarios.wiring import robot_walking_config
from drake_carry.viz.walking_plots import plot_walk
from drake_carry.walking import plan_walk, standard_path
from drake_carry.walking.plan_checks import summary

PLANS = (("paper", 0.2), ("fast", 0.4))  # walking config, speed along the straight path (m/s)
WALK_SPEED_MPS = 0.4  # the report's walk; its other settings are diagrams/walk.yaml's


def plan_summary(config_name: str, speed: float, context: ReportContext) -> tuple[dict, str]:
    """Plan the straight path at `speed` with TALOS's CoM height and foot separation;
    the `walk-plan` summary and the Fig. 8-style figure's file name."""
    config = robot_walking_config(config_name)
    plan = plan_walk(standard_path("straight", speed, config.initial_double_support_s), config)
    figure = plot_walk(plan, context.out / f"walk_plan_{config_name}.png")
    return dict(summary(plan), period_s=config.period_s,
                step_duration_s=config.step_duration_s), figure.name


def section_walk_plan(context: ReportContext) -> Section:
    """CoM, ZMP and footsteps along a straight path with the `paper` and `fast` configs."""
    rows, numbers, figures = [], {}, []
    for name, speed in PLANS:
        plan, figure = plan_summary(name, speed, context)
        numbers[name] = plan
        figures.append(f"![walking plan, {name}]({figure})")
        rows.append((name, f"{plan['period_s']:g}", f"{plan['step_duration_s']:g}",
                     plan["reference_speed_mps"], plan["mean_speed_mps"],
                     plan["zmp_margin_min_m"] * 1e3, plan["max_step_m"],
                     plan["footsteps"] - 2, plan["nmpc_ms_median"], plan["nmpc_ms_p95"]))
    rows.append(("paper's (Sec. III, Fig. 8)", "0.3", "2.4", "≤ 0.2", "—", "—", "≤ 0.4", "—",
                 "—", "—"))
    header = ["config", "T (s)", "step (s)", "reference speed (m/s)", "CoM mean speed (m/s)",
              "ZMP margin min (mm)", "max step (m)", "steps", "NMPC median (ms)",
              "NMPC p95 (ms)"]
    text = ("A straight 3 m path, TALOS's half-sitting CoM height and foot separation. The "
            "ZMP margin is its distance inside the support polygon (recomputed from the CoM).")
    return Section("\n\n".join([text, markdown_table(header, rows), " ".join(figures)]),
                   numbers)


def section_walk(context: ReportContext) -> Section:
    """TALOS simulated walking at 0.4 m/s (NMPC -> whole-body QP -> plant), the rest of
    its settings from diagrams/walk.yaml; full only."""
    if context.quick:
        return Section("Skipped in --quick (about half a minute of simulation).",
                       {"skipped": "quick"})
    walk = load_scenario(WalkScenario, "walk")
    walk.speed_mps = WALK_SPEED_MPS
    sim = build_walk_diagram(walk)
    metrics = walk_report(walk, sim, runner.run(sim, sim.duration_s))
    rows = [("fell", metrics["fell"]), ("distance (m)", metrics["distance_m"]),
            ("mean speed over the stepping time (m/s)", metrics["mean_speed_mps"]),
            ("best 2 s CoM speed (m/s)", metrics["sustained_speed_mps"]),
            ("CoM tracking RMSE (mm)", metrics["com_tracking_rmse_m"] * 1e3),
            ("worst foot landing error (mm)", metrics["foot_landing_error_max_m"] * 1e3),
            ("steps", metrics["steps"]), ("QP failures", metrics["qp_failures"]),
            ("controller tick median (ms)", metrics["wbc_ms_median"]),
            ("NMPC median (ms)", metrics["nmpc_ms_median"]),
            ("simulated time (s)", metrics["duration_s"]),
            ("real-time factor", metrics["realtime_factor"])]
    text = (f"`drake-carry walk --path {walk.path} --speed {walk.speed_mps:g} "
            f"--distance {walk.distance_m:g}`: the NMPC walking pattern generator "
            f"({walk.walking_config} config) drives the whole-body controller of the simulated "
            "TALOS (no partner, no table). The paper gives no numbers for walking alone (its "
            "Gazebo simulation carries the table).")
    return Section(text + "\n\n" + markdown_table(["metric", "value"], rows), metrics)
