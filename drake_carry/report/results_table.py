"""The README's Results table, made from the numbers of one `drake-carry report` run
(`report.json` beside `report.md`), so that the README and the report cannot disagree.

`scripts/update_readme_results.py` rewrites the table between the README's markers;
a test checks that the README holds what this module makes of docs/results/report.json.
"""

from __future__ import annotations

BEGIN = "<!-- results table: scripts/update_readme_results.py -->"
END = "<!-- end of results table -->"

HEADER = "| result | ours | paper |\n|---|---|---|"
PAPER_TABLE_I = {"N0=25,N_OC=100": "0.08 / 0.08 / 0.74", "N0=50,N_OC=100": "0.04 / 0.04 / 0.45",
                 "N0=50,N_OC=200": "0.07 / 0.07 / 0.76"}


def _pm(numbers: dict, prefix: str, key: str, unit: str) -> str:
    return f"{numbers[f'{prefix}{key}_mean']:.3f} ± {numbers[f'{prefix}{key}_std']:.3f} {unit}"


def _model_row(weights: str, label: str, model: dict, paper: str) -> str:
    return (f"| OC model vs measured, {label}: d_xy / d_theta / duration error | "
            f"{_pm(model, f'{weights}_', 'd_xy', 'm')} / "
            f"{_pm(model, f'{weights}_', 'd_theta', 'rad')} / "
            f"{model[f'{weights}_duration_error_mean']:+.0%} | {paper} |")


def results_rows(sections: dict) -> list[str]:
    """The table's rows from the report's section numbers (`report.json`'s `sections`)."""
    study = sections["Human-human study (Sec. II-A)"]
    model = sections["OC model against the measured means (Sec. II-B, Fig. 4)"]
    table_i = sections["Prediction accuracy (Table I)"]
    plan = sections["Walking plan (Sec. III, Fig. 8)"]["paper"]
    walk = sections["Dynamic walk of the simulated TALOS"]
    follow = sections["TALOS following a replayed carriage"]
    carry = sections["TALOS carrying the table with a simulated human"]
    rows = [
        f"| forward vs reversed return path: d_xy / d_theta | "
        f"{_pm(study, 'symmetry_', 'd_xy', 'm')}"
        f" / {_pm(study, 'symmetry_', 'd_theta', 'rad')} | 0.17 ± 0.11 m / 0.16 ± 0.14 rad |",
        _model_row("paper", "Eq. 5 weights", model,
                   "0.12 ± 0.12 m / 0.36 ± 0.61 rad (fitted weights)"),
        _model_row("fitted", "`fitted` weights (extended model)", model, ""),
        _model_row("fitted-timed", "`fitted-timed` weights (extended model)", model, ""),
    ]
    for key, paper in PAPER_TABLE_I.items():
        row = table_i[key]
        rows.append(f"| Table I, N0={row['n0']}, N_OC={row['noc']}: d_xy / d_theta / d_pred "
                    f"({row['solve_ms_median']:.1f} ms median solve) | {row['d_xy_mean']:.3f} m / "
                    f"{row['d_theta_mean']:.3f} rad / {row['d_pred_mean']:.2f} m | {paper} |")
    rows += [
        f"| walking plan, `paper` config (T = {plan['period_s']:g} s, "
        f"{plan['step_duration_s']:g} s "
        f"steps), {plan['reference_speed_mps']:.1f} m/s | ZMP margin ≥ "
        f"{plan['zmp_margin_min_m'] * 1e3:.0f} mm, steps ≤ {plan['max_step_m']:.2f} m, CoM at "
        f"{plan['mean_speed_mps']:.2f} m/s | 0.2 m/s, steps up to 0.4 m |",
        f"| TALOS walking {walk['distance_m']:.1f} m at {walk['speed_mps']:g} m/s (NMPC + "
        f"whole-body QP) | {'FELL' if walk['fell'] else 'no fall'}, CoM RMSE "
        f"{walk['com_tracking_rmse_m'] * 1e3:.1f} mm, landings ≤ "
        f"{walk['foot_landing_error_max_m'] * 1e3:.1f} mm, real-time factor "
        f"{walk['realtime_factor']:.2f} | — |",
        f"| TALOS following `{follow['trajectory']}` as subject {follow['robot_side']}, led by "
        f"the predictor | {'FELL' if follow['fell'] else 'no fall'}, grip gap "
        f"{follow['grip_gap_rmse_m']:.2f} m RMSE, {follow['grip_gap_max_m']:.2f} m max, "
        f"{follow['grip_gap_final_m']:.2f} m at the end; best 2 s at "
        f"{follow['sustained_speed_mps']:.2f} m/s | robot limited to 0.2 m/s |",
        f"| TALOS and a simulated human handling the 20.7 kg table (`{carry['trajectory']}`, "
        f"TALOS at subject {carry['robot_side']}'s end: grasp, lift, carry, set down, "
        f"release) | {'FELL' if carry['fell'] else 'no fall'}, "
        f"{'lifted' if carry['lifted'] else 'NOT lifted'} to {carry['table_height_mean_m']:.2f} m "
        f"(legs {carry['table_clearance_min_m']:.2f} m above the floor, tilt "
        f"{carry['table_tilt_max_rad']:.2f} rad), {carry['hand_vertical_force_mean_n']:.0f} N in "
        f"TALOS's hands, carried at {carry['table_speed_mean_mps']:.2f} m/s (the humans: "
        f"{carry['replay_speed_mean_mps']:.2f} m/s), set down "
        f"{carry['set_down_error_m']:.2f} m / {carry['set_down_error_rad']:.2f} rad from the goal "
        f"and {'released' if carry['released'] else 'NOT released'}; the human pulls "
        f"{carry['human_force_mean_n']:.0f} N on average | 0.2 m/s at most (Gazebo), lifted "
        f"with two fake 15 N forces, 60-80 N in the robot's hands |",
    ]
    return rows


def results_block(sections: dict) -> str:
    """The README's block: markers, header and rows."""
    return "\n".join([BEGIN, HEADER, *results_rows(sections), END])


def replace_block(readme: str, sections: dict) -> str:
    """`readme` with the text between the markers replaced by a fresh table."""
    if BEGIN not in readme or END not in readme:
        raise ValueError("the README has no results table markers")
    before, rest = readme.split(BEGIN, 1)
    _, after = rest.split(END, 1)
    return before + results_block(sections) + after
