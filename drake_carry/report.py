"""`drake-carry report`: one Markdown page (with its PNGs) regenerating the paper's results.

Every number on the page is computed in the run that writes it; the paper's values
appear beside ours, labelled as the paper's. A section whose inputs are missing (a
data folder lacking files, say) is written as unavailable, with the reason.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Sequence

import numpy as np
from tqdm import tqdm

from drake_carry import analysis
from drake_carry.data import Dataset
from drake_carry.errors import BadInput
from drake_carry.files import atomic_write
from drake_carry.plotting import plot_paths
from drake_carry.table_model.comparison import compare_one, summarise
from drake_carry.table_model.generation import TrajectoryGenerator
from drake_carry.table_model.weights import PAPER_WEIGHTS, load_weights


@dataclass
class Section:
    """A piece of Markdown and the headline numbers it computed."""

    markdown: str
    numbers: dict = field(default_factory=dict)


@dataclass(frozen=True)
class ReportContext:
    """What every section may read: the data, where figures go, the reduced mode."""

    data: Dataset
    out: Path
    quick: bool


def markdown_table(header: Sequence[str], rows: Sequence[Sequence]) -> str:
    """A Markdown table; floats with three decimals."""
    def cell(value) -> str:
        return f"{value:.3f}" if isinstance(value, (float, np.floating)) else str(value)

    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(cell(v) for v in row) + " |" for row in rows]
    return "\n".join(lines)


def section_analysis(context: ReportContext) -> Section:
    data = context.data
    symmetry = analysis.forward_return_symmetry(data)
    holonomy = analysis.holonomy(data)
    leaders = analysis.leader_differences(data)
    durations = analysis.durations_table(data)
    parts = [f"_Note: {analysis.PER_TRIAL_NOTE}._", "### Forward vs return paths"]
    if symmetry:
        d_xy = np.array([s.d_xy for s in symmetry])
        d_theta = np.array([s.d_theta for s in symmetry])
        parts.append(markdown_table(["goal", "d_xy (m)", "d_theta (rad)"],
                                    [(s.goal, s.d_xy, s.d_theta) for s in symmetry]))
        parts.append(f"Mean over goals: d_xy {d_xy.mean():.3f} +- {d_xy.std():.3f} m, d_theta "
                     f"{d_theta.mean():.3f} +- {d_theta.std():.3f} rad (mean paths). "
                     "Paper (individual pairs): 0.17 +- 0.11 m, 0.16 +- 0.14 rad.")
    else:
        parts.append("Unavailable: no goal has both its forward and return files.")
    parts.append("### Holonomy: the heading against the direction of travel\n"
                 "Offset from the heading axis (either way along it), over moving samples.")
    parts.append(markdown_table(
        ["trajectory", "mean (rad)", "max (rad)", "> 30 deg (fraction)", "max at (% of time)"],
        holonomy[["trajectory", "mean_offset_rad", "max_offset_rad", "oblique_fraction",
                  "max_offset_at_percent"]].itertuples(index=False)))
    most = holonomy.loc[holonomy.mean_offset_rad.idxmax()]
    parts.append(f"Most sideways: {most.trajectory} (mean offset {most.mean_offset_rad:.2f} rad;"
                 " the paper notes the table moves orthogonally to its heading towards one goal).")
    parts.append("### Leader groups (forward paths)")
    parts.append(markdown_table(["trajectory", "groups", "d_xy (m)", "d_theta (rad)"],
                                leaders.itertuples(index=False)) if not leaders.empty
                 else "Unavailable: no forward file holds leader groups.")
    parts.append("### Durations and speeds (per trajectory and leader)")
    parts.append(markdown_table(
        ["trajectory", "leader", "trials", "duration mean (s)", "std (s)", "min (s)", "max (s)",
         "speed mean (m/s)"],
        durations[["trajectory", "leader", "duration_s_count", "duration_s_mean",
                   "duration_s_std", "duration_s_min", "duration_s_max",
                   "speed_mps_mean"]].itertuples(index=False)))
    numbers = {"symmetry_d_xy_mean": float(np.mean([s.d_xy for s in symmetry])) if symmetry
               else None, "most_sideways": str(most.trajectory)}
    return Section("\n\n".join(parts), numbers)


def section_model(context: ReportContext) -> Section:
    trajectories = context.data.trajectories()
    if context.quick:
        trajectories = trajectories[:2]
    weight_sets = {"paper": PAPER_WEIGHTS}
    try:
        weight_sets["fitted"] = load_weights("fitted")
    except BadInput:
        pass
    summaries, plotted = {}, []
    for label, weights in weight_sets.items():
        generator = TrajectoryGenerator(weights)
        summaries[label] = (summarise([compare_one(generator, m) for m in trajectories]),
                            generator)
    parts = [markdown_table(
        ["weights", "d_xy (m)", "d_theta (rad)", "d_xy_time (m)", "duration error (mean)"],
        [(label, s["d_xy_mean"], s["d_theta_mean"], s["d_xy_time_mean"], s["duration_error_mean"])
         for label, (s, _) in summaries.items()])]
    parts.append("Paper (fitted weights vs individual trials): d_xy 0.12 +- 0.12 m, "
                 "d_theta 0.36 +- 0.61 rad.")
    rows = []
    for index, measured in enumerate(trajectories):
        per_weights = {label: s["rows"][index] for label, (s, _) in summaries.items()}
        rows.append((measured.name, *(v for row in per_weights.values()
                                      for v in (row["d_xy"], row["d_theta"]))))
    parts.append(markdown_table(
        ["trajectory", *(f"{label} {metric}" for label in summaries
                         for metric in ("d_xy (m)", "d_theta (rad)"))], rows))
    for measured in trajectories[:1] if context.quick else trajectories[::2]:
        generated = {f"OC ({label})": generator.generate(measured.table[0],
                                                         measured.table[-1]).poses
                     for label, (_, generator) in summaries.items()}
        figure = plot_paths(context.out / f"model_{measured.name}.png", measured.name,
                            measured.table, generated,
                            {"subject 1": measured.subject1, "subject 2": measured.subject2})
        plotted.append(f"![{measured.name}]({figure.name})")
    parts.append(" ".join(plotted))
    numbers = {f"{label}_d_xy_mean": s["d_xy_mean"] for label, (s, _) in summaries.items()}
    return Section("\n\n".join(parts), numbers)


SECTIONS: list[tuple[str, Callable[[ReportContext], Section]]] = [
    ("Human-human study (Sec. II-A)", section_analysis),
    ("OC model against the measured means (Sec. II-B, Fig. 4)", section_model),
]


def write_report(data: Dataset, out: Path, quick: bool = False) -> dict:
    """Compute every section and write `out/report.md`; returns the headline numbers."""
    out.mkdir(parents=True, exist_ok=True)
    context = ReportContext(data, out, quick)
    began = time.perf_counter()
    sections = {}
    for title, build in tqdm(SECTIONS, desc="report", unit="section"):
        try:
            sections[title] = build(context)
        except BadInput as reason:
            sections[title] = Section(f"Unavailable: {reason}", {"unavailable": str(reason)})
    page = [f"# drake_carry report\n\nData: `{data.folder}`"
            f"{' (quick: reduced)' if quick else ''}. Regenerate with "
            f"`drake-carry report --out {out}{' --quick' if quick else ''}`."]
    page += [f"## {title}\n\n{section.markdown}" for title, section in sections.items()]
    with atomic_write(out / "report.md") as stream:
        stream.write("\n\n".join(page) + "\n")
    return {"report": str(out / "report.md"), "wall_s": time.perf_counter() - began,
            "sections": {title: section.numbers for title, section in sections.items()}}
