"""`drake-carry report`: one Markdown page (with its PNGs) regenerating the paper's results.

Every number on the page is computed in the run that writes it; the paper's values
appear beside ours, labelled as the paper's. A section whose inputs are missing (a
data folder lacking files, say) is written as unavailable, with the reason. Each
section is a function of the `ReportContext` returning a `Section`, listed in `SECTIONS`.
"""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Callable, Sequence

from tqdm import tqdm

from drake_carry.errors import BadInput
from drake_carry.files import atomic_write, json_safe
from drake_carry.report.following import section_carry, section_follow
from drake_carry.report.model import section_model, section_model_cv, section_weights
from drake_carry.report.page import ReportContext, Section, markdown_table
from drake_carry.report.prediction import section_prediction_figure, section_table_i
from drake_carry.report.proactivity import section_proactivity
from drake_carry.report.study import section_analysis
from drake_carry.report.walking import section_walk, section_walk_plan
from drake_carry.study.data import Dataset
from drake_carry.sweep.engine import Engine, SerialEngine

__all__ = ["SECTIONS", "ReportContext", "Section", "markdown_table", "write_report"]

SECTIONS: list[tuple[str, Callable[[ReportContext], Section]]] = [
    ("Human-human study (Sec. II-A)", section_analysis),
    ("IOC weights beside Eq. 5", section_weights),
    ("OC model against the measured means (Sec. II-B, Fig. 4)", section_model),
    ("The shipped fit's recipe, cross-validated on goals it has not seen", section_model_cv),
    ("Prediction accuracy (Table I)", section_table_i),
    ("Predictions along one trajectory (Fig. 7)", section_prediction_figure),
    ("Walking plan (Sec. III, Fig. 8)", section_walk_plan),
    ("Dynamic walk of the simulated TALOS", section_walk),
    ("TALOS following a replayed carriage", section_follow),
    ("TALOS carrying the table with a simulated human", section_carry),
    ("Pro-activity: four lead strategies, the human's effort", section_proactivity),
]


def write_report(data: Dataset, out: Path, quick: bool = False,
                 extra_weights: Sequence[str] = (), engine: Engine | None = None) -> dict:
    """Compute every section and write `out/report.md`; returns the headline numbers. The
    sections' loops over trajectories run on `engine` (default: in this process)."""
    out.mkdir(parents=True, exist_ok=True)
    context = ReportContext(data, out, quick, tuple(extra_weights), engine or SerialEngine())
    began = time.perf_counter()
    sections, seconds = {}, {}
    for title, build in tqdm(SECTIONS, desc="report", unit="section"):
        started = time.perf_counter()
        try:
            sections[title] = build(context)
        except BadInput as reason:
            sections[title] = Section(f"Unavailable: {reason}", {"unavailable": str(reason)})
        seconds[title] = time.perf_counter() - started
    options = ("".join(f" --weights {spec}" for spec in extra_weights)
               + (" --quick" if quick else ""))
    page = [f"# drake_carry report\n\nData: `{data.label}`"
            f"{' (quick: reduced)' if quick else ''}. Regenerate with "
            f"`drake-carry report --out {out}{options}`; "
            f"{time.perf_counter() - began:.0f} s on the machine that wrote it."]
    page += [f"## {title}\n\n{section.markdown}\n\n_Computed in {seconds[title]:.1f} s._"
             for title, section in sections.items()]
    summary = {"report": str(out / "report.md"), "wall_s": time.perf_counter() - began,
               "section_s": seconds, "quick": quick, "data": data.label,
               "sections": {title: section.numbers for title, section in sections.items()}}
    with atomic_write(out / "report.json") as stream:  # the numbers (README Results table)
        json.dump(json_safe(summary), stream, indent=1)
    with atomic_write(out / "report.md") as stream:
        stream.write("\n\n".join(page) + "\n")
    return summary
