"""Report section: the human-human study's data analysis (paper Sec. II-A)."""

from __future__ import annotations

import numpy as np

from drake_carry.report.page import ReportContext, Section, markdown_table
from drake_carry.study import analysis


def section_analysis(context: ReportContext) -> Section:
    """Forward/return symmetry, holonomy, leader groups, durations and speeds."""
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
    numbers = {f"symmetry_{key}_{stat}": float(reduce([getattr(s, key) for s in symmetry]))
               if symmetry else None
               for key in ("d_xy", "d_theta") for stat, reduce in (("mean", np.mean),
                                                                   ("std", np.std))}
    numbers["most_sideways"] = str(most.trajectory)
    return Section("\n\n".join(parts), numbers)
