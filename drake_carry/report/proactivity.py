"""Pro-activity: the four lead strategies (`scenarios.carry.LEADS`) on the same carries
(every trajectory, TALOS at either end). Per strategy: the runs, falls and failures,
and the medians over the runs of the human's effort, the force in TALOS's hands and the
table's lag and pace; the comparison's bars (the human's work per metre of table travel
against `reactive` and `oracle`, the runs at the humans' pace, the turning goals'
headings); a Markdown table and a figure. The runs go through the sweep engine, their
rows to `proactivity.csv` beside the report: a re-run computes only the missing ones
and those an earlier version of the code computed (`sweep.code_version`)."""

from __future__ import annotations

import functools
import statistics
from typing import Any, Mapping, Sequence

from drake_carry.report.page import ReportContext, Section, markdown_table
from drake_carry.scenarios.carry import LEADS, CarryScenario, run_carry
from drake_carry.scenarios.settings import load_scenario, with_overrides
from drake_carry.study.data import Dataset
from drake_carry.sweep.engine import Engine
from drake_carry.sweep.rows import ERROR, RunSpec
from drake_carry.sweep.sweep import run_sweep
from drake_carry.viz.sweep_plots import plot_distributions

ROWS_FILE = "proactivity.csv"
LAG_BAR_M = 0.30          # the table's lag behind the replay, RMSE, at most
PACE_SHARE = 0.15         # its mean speed within this share of the replayed carriage's
HEADING_BAR_RAD = 0.25    # a turning (`gris`) carriage ends this close to its heading
MEDIANS = (("human_force_mean_n", "human force mean (N)"),
           ("human_force_p95_n", "human force p95 (N)"),
           ("human_force_limit_fraction", "time at the force limit"),
           ("human_work_per_m_j", "human work per metre (J/m)"),
           ("hand_horizontal_force_mean_n", "TALOS's hands, horizontal (N)"),
           ("table_lag_rmse_m", "table lag RMSE (m)"),
           ("table_speed_mean_mps", "table speed (m/s)"),
           ("replay_speed_mean_mps", "the humans' speed (m/s)"),
           ("time_to_goal_s", "time to goal (s)"))
FIGURE = (("human_work_per_m_j", "human work per metre of table travel (J/m)"),
          ("human_force_mean_n", "human's horizontal force, mean (N)"),
          ("table_lag_rmse_m", "table behind the replay, RMSE (m)"))


def proactivity_specs(trajectories: Sequence[str], leads: Sequence[str] = LEADS,
                      settings: Mapping[str, Any] | None = None) -> list[RunSpec]:
    """A carry per trajectory, TALOS's end and lead strategy, each with the dotted
    `settings` over the shipped ones (`{"admittance.max_speed_mps": 0.4}`; none: the
    shipped settings, the report's runs)."""
    return [RunSpec("carry", {**(settings or {}), "trajectory": name, "robot_side": side,
                              "lead": lead})
            for name in trajectories for side in (1, 2) for lead in leads]


def carry_scenario(spec: RunSpec) -> CarryScenario:
    """The scenario of the carry `spec` asks for: the shipped `carry.yaml` with the
    spec's dotted overrides, as `drake-carry carry --set KEY=VALUE` makes it."""
    return with_overrides(load_scenario(CarryScenario, "carry"), spec.overrides,
                          "the sweep's settings").validate()


def carry_run(spec: RunSpec, data: Dataset) -> dict:
    """The report of the carry `spec` asks for (`carry_scenario`)."""
    return run_carry(carry_scenario(spec), data)[0]


def proactivity_rows(specs: Sequence[RunSpec], data: Dataset, engine: Engine, out,
                     progress: bool = False) -> tuple[list[dict], int]:
    """The carries' rows, appended to the CSV `out` as they arrive (rows already there
    are reused), and how many were run."""
    result = run_sweep(functools.partial(carry_run, data=data), specs, engine, out,
                       progress=progress, description="pro-activity")
    return result.rows, result.computed


def _ok(rows: Sequence[dict], lead: str) -> list[dict]:
    return [r for r in rows if r["lead"] == lead and not r.get(ERROR)]


def _median(rows: Sequence[dict], key: str) -> float | None:
    values = [r[key] for r in rows if r.get(key) is not None]
    return float(statistics.median(values)) if values else None


def at_pace(row: dict) -> bool:
    """The table stayed near the replay (lag RMSE <= LAG_BAR_M) at the humans' own pace
    (its mean speed within PACE_SHARE of the replayed carriage's)."""
    lag, speed, pace = (row.get(k) for k in ("table_lag_rmse_m", "table_speed_mean_mps",
                                             "replay_speed_mean_mps"))
    return (lag is not None and lag <= LAG_BAR_M and bool(pace)
            and abs(speed - pace) <= PACE_SHARE * pace)


def summarise_leads(rows: Sequence[dict[str, Any]]) -> dict[str, dict[str, Any]]:
    """Per lead strategy present in `rows`: runs, failed runs, falls, QP and predictor
    failures, runs at the humans' pace (`at_pace`), turning carriages (`gris`) ending
    within HEADING_BAR_RAD of their heading, and the MEDIANS."""
    summary = {}
    for lead in [lead for lead in LEADS if any(r["lead"] == lead for r in rows)]:
        ran = [r for r in rows if r["lead"] == lead]
        ok = _ok(rows, lead)
        turning = [r for r in ok if "gris" in str(r["trajectory"])]
        summary[lead] = {
            "runs": len(ran), "failed": len(ran) - len(ok),
            "falls": sum(bool(r["fell"]) for r in ok),
            "qp_failures": sum(int(r["qp_failures"]) for r in ok),
            "predictor_failures": sum(int(r["predictor_failures"]) for r in ok),
            "at_pace": sum(at_pace(r) for r in ok),
            "turning_on_heading": sum(r["table_goal_error_rad"] <= HEADING_BAR_RAD
                                      for r in turning),
            "turning": len(turning),
            **{key: _median(ok, key) for key, _ in MEDIANS}}
    return summary


def work_against(summary: dict[str, dict], lead: str, baseline: str) -> float | None:
    """`lead`'s median human work per metre over `baseline`'s, minus 1 (-0.3: 30 % less)."""
    if lead not in summary or baseline not in summary:
        return None
    ours, theirs = (summary[k]["human_work_per_m_j"] for k in (lead, baseline))
    return None if ours is None or not theirs else ours / theirs - 1.0


def leads_markdown(summary: dict[str, dict]) -> str:
    """The per-strategy table and the comparison's ratios."""
    def cell(value) -> str:
        return "n/a" if value is None else value

    header = ["lead", "runs", "failed", "falls", "QP / predictor failures", "at the pace",
              "turning on heading", *(label for _, label in MEDIANS)]
    lines = [[lead, s["runs"], s["failed"], s["falls"],
              f"{s['qp_failures']} / {s['predictor_failures']}", f"{s['at_pace']}/{s['runs']}",
              f"{s['turning_on_heading']}/{s['turning']}", *(cell(s[key]) for key, _ in MEDIANS)]
             for lead, s in summary.items()]
    ratios = [f"`{lead}` against `{base}`: {value:+.0%}" for lead, base in
              (("predictor", "reactive"), ("predictor", "oracle"), ("oracle", "reactive"))
              if (value := work_against(summary, lead, base)) is not None]
    return (markdown_table(header, lines) + "\n\nMedian human work per metre, "
            + ("; ".join(ratios) or "no pair of strategies to compare") + ".")


def section_proactivity(context: ReportContext) -> Section:
    """The four lead strategies on every trajectory and both ends; full only."""
    if context.quick:
        return Section("Skipped in --quick (4 strategies x every trajectory x 2 ends).",
                       {"skipped": "quick"})
    rows, computed = proactivity_rows(proactivity_specs(context.data.names()), context.data,
                                      context.engine, context.out / ROWS_FILE)
    summary = summarise_leads(rows)
    leads = list(summary)
    figure = plot_distributions(
        context.out / "proactivity.png", "lead strategies: every trajectory, both ends",
        leads, {label: [[r.get(key) for r in _ok(rows, lead)] for lead in leads]
                for key, label in FIGURE})
    text = (f"{len(rows)} carries (`carry --lead L --trajectory T --robot-side S`, the shipped "
            f"settings; {computed} run for this report, the others read from `{ROWS_FILE}`, "
            "written by `benchmarks/bench_proactivity.py` or an earlier report). `predictor`: "
            "TALOS walks its prediction, moved by the lead the force it feels asks for; "
            "`reactive`: only where it is pulled; `prediction-only`: the paper's robot; "
            "`oracle`: the replayed carriage's own future (an upper bound). Medians over the "
            "runs that did not fail; the human's work is the integral of |F . v| of its hands "
            f"over the carry, per metre of the table's travel; \"at the pace\": lag RMSE <= "
            f"{LAG_BAR_M} m and mean speed within {PACE_SHARE:.0%} of the humans'.")
    return Section(f"{text}\n\n{leads_markdown(summary)}\n\n![leads]({figure.name})",
                   {"leads": summary,
                    "work_vs_reactive": work_against(summary, "predictor", "reactive"),
                    "work_vs_oracle": work_against(summary, "predictor", "oracle")})
