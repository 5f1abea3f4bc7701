"""Benchmark: the carry with a late, noisy table pose against the clean carry.

    .venv/bin/python benchmarks/bench_sensing.py [--all] [--out FILE] [--workers N]
                                                 [--scheduler ADDR]

Per carriage (the fault matrix's two) and TALOS at either end, four carries: clean;
`noisy-pose@0` as TALOS reads it by default (its `TablePoseFilter`); the same stream read
as it comes (`pose_filter.enabled: false`); and the stream sampled at 100 Hz with neither
noise nor delay, read as it comes, which measures how much a perturbation this small
moves the results on its own. `--all` adds the first two on every mean trajectory. The rows go
to `--out` as they arrive (default: docs/results/sensing.csv; resumed). Prints, per
carry and sensing, the goal error and the human's work per metre against the clean
run's, whether both are within 20 %, and their medians over the carries.
"""

from __future__ import annotations

import statistics

from cli_runs import sweep_parser, trajectory_names

from drake_carry.commands.runs import run_spec
from drake_carry.report.page import markdown_table
from drake_carry.sweep.engine import engine_for
from drake_carry.sweep.rows import ERROR, RunSpec
from drake_carry.sweep.sweep import run_sweep

MATRIX_TRAJECTORIES = ("d2_p7_jaune_1", "d1_p4_gris_1")  # bench_faults's
SAME_WITHIN = 0.20  # the bar: goal error and human effort, against the clean run
NOISY = ["noisy-pose@0"]
SENSINGS = {  # name: the overrides of the clean carry
    "clean": {},
    "noisy, filtered": {"faults": NOISY},
    "noisy, as it comes": {"faults": NOISY, "pose_filter.enabled": False},
    "sampled only": {"faults": NOISY, "pose_filter.enabled": False,
                     "fault_sizes.pose_noise_m": 0.0, "fault_sizes.pose_noise_rad": 0.0,
                     "fault_sizes.pose_delay_s": 0.0},
}
WIDE_SENSINGS = ("clean", "noisy, filtered")  # `--all`'s on every trajectory
COMPARED = ("table_goal_error_m", "human_work_per_m_j")


def sensing_specs(trajectories, sensings=tuple(SENSINGS)) -> dict[str, RunSpec]:
    """The runs of `sensings` (names of SENSINGS) by key; `sensing_of` names a run's."""
    return {spec.key: spec for spec in (
        RunSpec("carry", {"trajectory": name, "robot_side": side, **SENSINGS[sensing]})
        for sensing in sensings for name in trajectories for side in (1, 2))}


def sensing_of(spec: RunSpec) -> str:
    extra = {k: v for k, v in spec.overrides.items() if k not in ("trajectory", "robot_side")}
    return next(name for name, overrides in SENSINGS.items() if overrides == extra)


def against_clean(clean: dict[tuple, dict], rows: list[dict], label: str) -> list[list]:
    """Per row of `rows` with a clean run of its (trajectory, TALOS's end) in `clean`: the
    COMPARED metrics, clean and `label`'s, their relative changes, and whether all are
    within SAME_WITHIN."""
    lines = []
    for r in rows:
        base = clean.get((r["trajectory"], r["robot_side"]))
        if base is None or r.get(ERROR):
            continue
        changes = [r[k] / base[k] - 1.0 if base[k] else None for k in COMPARED]
        lines.append([label, r["trajectory"], r["robot_side"],
                      *(v for k in COMPARED for v in (base[k], r[k])),
                      *(f"{v:+.0%}" if v is not None else "n/a" for v in changes),
                      all(v is not None and abs(v) <= SAME_WITHIN for v in changes)])
    return lines


AGAINST_CLEAN_HEADER = ["sensing", "trajectory", "TALOS's end", "goal error clean (m)",
                        "goal error (m)", "work clean (J/m)", "work (J/m)",
                        "goal error change", "work change", f"both within {SAME_WITHIN:.0%}"]


def summary(rows_by_sensing: dict[str, list[dict]]) -> str:
    """Per sensing: carries, falls, the medians and means of the COMPARED metrics."""
    lines = []
    for name, rows in rows_by_sensing.items():
        ok = [r for r in rows if not r.get(ERROR)]
        lines.append([name, len(rows), sum(bool(r["fell"]) for r in ok),
                      *(f(r[k] for r in ok) for k in COMPARED
                        for f in (statistics.median, statistics.fmean))])
    return markdown_table(["sensing", "carries", "falls", "goal error, median (m)",
                           "goal error, mean (m)", "work, median (J/m)", "work, mean (J/m)"],
                          lines)


def main(argv: list[str] | None = None) -> None:
    parser = sweep_parser(__doc__.splitlines()[0])
    parser.add_argument("--out", default="docs/results/sensing.csv",
                        help="the rows' CSV (resumed if it exists)")
    args = parser.parse_args(argv)
    specs = sensing_specs(MATRIX_TRAJECTORIES)
    if args.all:
        specs.update(sensing_specs(trajectory_names(args), WIDE_SENSINGS))
    with engine_for(args.workers, args.scheduler) as engine:
        rows = run_sweep(run_spec, list(specs.values()), engine, args.out, progress=True,
                         description="sensing").rows
    by_sensing: dict[str, list[dict]] = {name: [] for name in SENSINGS}
    for r in rows:
        by_sensing[sensing_of(specs[r["key"]])].append(r)
    print(summary(by_sensing), end="\n\n")
    clean = {(r["trajectory"], r["robot_side"]): r for r in by_sensing["clean"]
             if not r.get(ERROR)}
    lines = [line for name, rows_ in by_sensing.items() if name != "clean"
             for line in against_clean(clean, rows_, name)]
    print(markdown_table(AGAINST_CLEAN_HEADER, lines))


if __name__ == "__main__":
    main()
