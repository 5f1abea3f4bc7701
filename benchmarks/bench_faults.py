"""Benchmark: the fault matrix, every fault a carry survives (or not).

    .venv/bin/python benchmarks/bench_faults.py [--quick | --all | --trajectory NAME ...]
                                                [--fault NAME ...] [--out FILE]
                                                [--workers N] [--scheduler ADDR]

Each fault of `handling.faults` at its onset (`ONSETS`, s after the carry starts) x two
carriages (`d2_p7_jaune_1` straight, `d1_p4_gris_1` turning; `--quick`: the first;
`--all`: every mean trajectory; `--trajectory`: those named) x TALOS at either end
(`--fault`: only the faults named), and the same carries without a fault, on the sweep
engine (all local cores by default). The rows go to `--out` as they arrive (default
docs/results/faults.csv): an interrupted run resumes. Prints one line per fault (its
runs, falls, runs whose logs hold no NaN, tables dropped, the table's fastest approach
to the floor and to TALOS, the peak force in TALOS's hands, the set-down's distance from
the goal, what TALOS did after the onset, the recovery) and the noisy, late pose
against the clean runs.
"""

from __future__ import annotations

import json
import statistics
from collections import Counter

from bench_sensing import AGAINST_CLEAN_HEADER, against_clean
from cli_runs import print_row, sweep_parser, trajectory_names

from drake_carry.commands.runs import run_spec
from drake_carry.handling.faults import FAULT_NAMES
from drake_carry.report.page import markdown_table
from drake_carry.sweep.engine import engine_for
from drake_carry.sweep.rows import ERROR, RunSpec
from drake_carry.sweep.sweep import run_sweep

TRAJECTORIES = ("d2_p7_jaune_1", "d1_p4_gris_1")
CLEAN = "none"
# Mid-carriage for the events; the whole carry for a wrong load model or a bad sensor.
ONSETS = {name: 0.0 if name in ("heavier", "lighter", "noisy-pose") else 3.0
          for name in FAULT_NAMES}


def fault_specs(trajectories, faults=FAULT_NAMES) -> list[RunSpec]:
    """A clean carry and one per fault of `faults`, per trajectory and TALOS's end."""
    return [RunSpec("carry", {"trajectory": name, "robot_side": side,
                              "faults": [] if fault == CLEAN else [f"{fault}@{ONSETS[fault]:g}"]})
            for fault in (CLEAN, *faults) for name in trajectories for side in (1, 2)]


def fault_of(row: dict) -> str:
    faults = row["faults"] if isinstance(row["faults"], list) else json.loads(row["faults"])
    return faults[0].partition("@")[0] if faults else CLEAN


def _median(values) -> float | None:
    values = [v for v in values if v is not None]
    return float(statistics.median(values)) if values else None


def _max(rows, key) -> float | None:
    values = [r[key] for r in rows if r.get(key) is not None]
    return max(values) if values else None


def fault_table(rows: list[dict]) -> str:
    """One line per fault (and the clean runs): the matrix's Markdown table."""
    lines = []
    for fault in (CLEAN, *FAULT_NAMES):
        ran = [r for r in rows if fault_of(r) == fault]
        if not ran:
            continue
        ok = [r for r in ran if not r.get(ERROR)]
        reactions = Counter(r["fault_reaction"] or "never happened" for r in ok)
        lines.append([
            fault if fault == CLEAN else f"{fault}@{ONSETS[fault]:g}", len(ran),
            len(ran) - len(ok), sum(bool(r["fell"]) for r in ok),
            f"{sum(bool(r['logs_finite']) for r in ok)}/{len(ok)}",
            sum(bool(r["table_dropped"]) for r in ok),
            _max(ok, "table_floor_speed_max_mps"), _max(ok, "table_toward_robot_speed_max_mps"),
            _max(ok, "peak_hand_force_n"),
            f"{sum(int(r['qp_failures']) for r in ok)} / "
            f"{sum(int(r['predictor_failures']) for r in ok)}",
            _max(ok, "set_down_error_m"), _median(r["human_work_per_m_j"] for r in ok),
            _median(r["recovery_s"] for r in ok) if fault != CLEAN else None,
            "; ".join(f"{n}x {text}" for text, n in reactions.most_common()) if fault != CLEAN
            else ""])
    header = ["fault", "runs", "failed", "falls", "logs without NaN", "tables dropped",
              "into the floor, max (m/s)", "into TALOS, max (m/s)", "peak hand force (N)",
              "QP / predictor failures", "set down from the goal, max (m)",
              "human work per metre, median (J/m)", "recovery, median (s)",
              "TALOS after the onset"]
    return markdown_table(header, [["n/a" if v is None else v for v in line]
                                   for line in lines])


def noisy_against_clean(rows: list[dict]) -> str:
    """Per carry: the noisy, late pose's goal error and human work per metre against the
    clean run's (`bench_sensing.against_clean`)."""
    clean = {(r["trajectory"], r["robot_side"]): r for r in rows
             if fault_of(r) == CLEAN and not r.get(ERROR)}
    noisy = [r for r in rows if fault_of(r) == "noisy-pose"]
    return markdown_table(AGAINST_CLEAN_HEADER, against_clean(clean, noisy, "noisy, filtered"))


def main(argv: list[str] | None = None) -> None:
    parser = sweep_parser(__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help=f"{TRAJECTORIES[0]} only")
    parser.add_argument("--trajectory", action="append", metavar="NAME",
                        help="this carriage instead of the two (repeatable)")
    parser.add_argument("--fault", action="append", choices=FAULT_NAMES, metavar="NAME",
                        help="only this fault, and the clean carries (repeatable)")
    parser.add_argument("--out", default="docs/results/faults.csv",
                        help="the rows' CSV (resumed if it exists)")
    args = parser.parse_args(argv)
    trajectories = (trajectory_names(args) if args.all else args.trajectory
                    or (TRAJECTORIES[:1] if args.quick else TRAJECTORIES))
    specs = fault_specs(trajectories, args.fault or FAULT_NAMES)
    with engine_for(args.workers, args.scheduler) as engine:
        rows = run_sweep(run_spec, specs, engine, args.out, progress=True,
                         description="faults").rows
    print(fault_table(rows), end="\n\n")
    print(noisy_against_clean(rows), end="\n\n")
    print_row(("fault", "trajectory", "side", "fell", "dropped", "floor_mps", "peak_n",
               "set_down_m", "recovery_s"))
    for r in rows:
        if r.get(ERROR):
            print_row((fault_of(r), r["trajectory"], r["robot_side"], f"error: {r[ERROR]}"))
            continue
        print_row((fault_of(r), r["trajectory"], r["robot_side"], r["fell"], r["table_dropped"],
                   f"{r['table_floor_speed_max_mps']:.2f}", f"{r['peak_hand_force_n']:.0f}",
                   r["set_down_error_m"], r["recovery_s"]))


if __name__ == "__main__":
    main()
