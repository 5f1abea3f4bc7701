"""Report sections: the IOC weights beside Eq. 5, and the OC model against the measured
mean paths with each weight set (paper Sec. II-B, Fig. 4)."""

from __future__ import annotations

from pathlib import Path

from drake_carry.errors import BadInput
from drake_carry.report.page import ReportContext, Section, markdown_table, plus_minus
from drake_carry.table_model.comparison import Comparison, summarise
from drake_carry.table_model.ioc_evaluation import InnerSolver
from drake_carry.table_model.weights import (
    CV_RECORD,
    FITTED_RESOURCES,
    WEIGHT_NAMES,
    CostWeights,
    load_weights,
    shipped_cv_record,
)
from drake_carry.viz.plots import plot_paths

# Sec. II-B.3: the OC model with the fitted weights against the individual trials.
PAPER_MODEL_DISTANCES = {"d_xy": (0.12, 0.12), "d_theta": (0.36, 0.61)}


def weight_sets(context: ReportContext) -> dict[str, CostWeights | str]:
    """The paper's (Eq. 5), the shipped fits and the context's extra files, by label;
    the reason instead of the weights where a set cannot be loaded."""
    sets: dict[str, CostWeights | str] = {}
    for spec in ("paper", *FITTED_RESOURCES, *context.extra_weights):
        label = spec if spec == "paper" or spec in FITTED_RESOURCES else Path(spec).stem
        try:
            sets[label] = load_weights(spec)
        except BadInput as reason:
            sets[label] = str(reason)
    return sets


def section_weights(context: ReportContext) -> Section:
    """The cost weights of every set beside the paper's Eq. 5."""
    rows, numbers = [], {}
    for label, weights in weight_sets(context).items():
        name = "paper (Eq. 5)" if label == "paper" else label
        if isinstance(weights, CostWeights):
            rows.append((name, *(f"{v:.4g}" for v in weights.values)))
            numbers[label] = weights.as_dict()
        else:
            rows.append((name, f"unavailable: {weights}", *["—"] * (len(WEIGHT_NAMES) - 1)))
            numbers[label] = {"unavailable": weights}
    text = ("Running weights `a` (alpha) and terminal weights `b` (beta) of the paper's OC "
            "cost, and the running terms `g` (gamma) this project adds beyond the paper "
            "(zero in the paper's model); a1 is fixed by the fit's scale.")
    return Section(text + "\n\n" + markdown_table(["weights", *WEIGHT_NAMES], rows), numbers)


def _summary_row(label: str, summary: dict) -> tuple:
    return (label, *(plus_minus(summary[f"{key}_mean"], summary[f"{key}_std"])
                     for key in ("d_xy", "d_theta", "d_xy_time", "duration_error")),
            summary["all_succeeded"])


def _trajectory_table(summary: dict) -> str:
    """Per trajectory: distances, generated and human durations; then the means."""
    keys = ("d_xy", "d_theta", "d_xy_time", "duration_s", "human_duration_s")
    rows = [(row["trajectory"], *(row[key] for key in keys), row["success"])
            for row in summary["rows"]]
    rows.append(("mean", *(sum(r[key] for r in summary["rows"]) / len(summary["rows"])
                           for key in keys), summary["all_succeeded"]))
    return markdown_table(["trajectory", "d_xy (m)", "d_theta (rad)", "d_xy_time (m)",
                           "OC duration (s)", "human duration (s)", "solved"], rows)


def _figures(context: ReportContext, comparisons: dict[str, list[Comparison]]) -> str:
    """Fig. 4 style, every weight set on one figure: the first trajectory (quick) or the
    forward path of every goal."""
    first = next(iter(comparisons.values()))
    chosen = range(1) if context.quick else range(0, len(first), 2)
    links = []
    for index in chosen:
        measured = first[index].measured
        generated = {f"OC ({label} weights)": runs[index].generated.poses
                     for label, runs in comparisons.items()}
        figure = plot_paths(context.out / f"model_{measured.name}.png", measured.name,
                            measured.table, generated,
                            {"subject 1": measured.subject1, "subject 2": measured.subject2})
        links.append(f"![{measured.name}]({figure.name})")
    return " ".join(links)


def section_model(context: ReportContext) -> Section:
    """Generate between each measured mean path's end poses with every weight set and
    score the distances (as `drake-carry compare` does)."""
    trajectories = context.data.trajectories()
    if context.quick:
        trajectories = trajectories[:2]
    sets = weight_sets(context)
    solver = InnerSolver(engine=context.engine)
    comparisons = {label: solver.solve(weights, trajectories)
                   for label, weights in sets.items() if isinstance(weights, CostWeights)}
    summaries = {label: summarise(runs) for label, runs in comparisons.items()}
    header = ["weights", "d_xy (m)", "d_theta (rad)", "d_xy_time (m)",
              "duration error (OC / human - 1)", "all solved"]
    rows = [_summary_row(label, summary) for label, summary in summaries.items()]
    rows += [(label, f"unavailable: {reason}", "—", "—", "—", "—")
             for label, reason in sets.items() if label not in summaries]
    rows.append(("paper's reported values (Sec. II-B.3, fitted weights vs individual trials)",
                 *(plus_minus(*PAPER_MODEL_DISTANCES[key], digits=2)
                   for key in ("d_xy", "d_theta")), "—", "—", "—"))
    parts = [f"Means ± std over {len(trajectories)} measured mean paths (ours).",
             markdown_table(header, rows)]
    for label, summary in summaries.items():
        parts += [f"#### {label} weights, per trajectory", _trajectory_table(summary)]
    parts.append(_figures(context, comparisons))
    numbers = {f"{label}_{key}": summary[key] for label, summary in summaries.items()
               for key in ("d_xy_mean", "d_xy_std", "d_theta_mean", "d_theta_std",
                           "d_xy_time_mean", "duration_error_mean")}
    return Section("\n\n".join(parts), numbers)


def section_model_cv(context: ReportContext) -> Section:
    """The nested cross-validation that chose the `fitted-cv` recipe, as recorded when
    the fit was made (it takes about an hour: not recomputed here)."""
    record = shipped_cv_record()
    rows = [(f["goal"], f["chosen"], f["d_xy_mean"], f["d_theta_mean"], f["d_xy_time_mean"],
             f"{100 * f['duration_abs_error_mean']:.1f}") for f in record["folds"]]
    for stat in ("mean", "std"):
        rows.append((stat, "", record[f"d_xy_{stat}"], record[f"d_theta_{stat}"],
                     record[f"d_xy_time_{stat}"],
                     f"{100 * record[f'duration_abs_error_{stat}']:.1f}"))
    choice = record["selection"]
    errors = ", ".join(f"`{name}` {error:.4f}" for name, error in choice["errors"].items())
    settings = record["config"]["settings"]
    budget = (f"{record['max_evaluations']} evaluations, `{settings['criterion']}` "
              f"criterion")
    if errors:
        procedure = (f"on the other goals each candidate recipe is cross-validated by goal "
                     f"({record['config']['nested']['inner_folds'] or 'one goal each'} "
                     f"folds), the best is fitted on all of them ({budget}) and scored on "
                     f"the goal left out. So the mean is the error of the whole recipe, its "
                     f"selection included, on goals it has not seen. On all the data the "
                     f"inner cross-validation chose `{choice['chosen']}` (criterion per "
                     f"left-out trajectory: {errors}).")
    else:
        procedure = (f"the one candidate recipe, `{choice['chosen']}`, is fitted on the "
                     f"other goals ({budget}) and scored on the goal left out: there is "
                     f"nothing to choose, so no inner cross-validation. So the mean is the "
                     f"recipe's error on goals it has not seen.")
    text = (f"Recorded in `{CV_RECORD}` when `fitted-cv` was fitted, not recomputed by this "
            f"report. Each goal is left out in turn; " + procedure)
    table = markdown_table(["left-out goal", "recipe chosen without it", "d_xy (m)",
                            "d_theta (rad)", "d_xy_time (m)", "|duration error| (%)"], rows)
    numbers = {key: record[key] for key in record if key.endswith(("_mean", "_std"))}
    numbers["chosen"] = choice["chosen"]
    return Section(text + "\n\n" + table, numbers)
