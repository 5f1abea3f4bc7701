"""Benchmark: TALOS and the simulated human handling the table.

    .venv/bin/python benchmarks/bench_carry.py [--all | --quick] [--speedup]
                                               [--workers N] [--scheduler ADDR]

One `drake-carry carry` per row (the whole task: grasp, lift, carry, set down,
release), run on the sweep engine (all local cores by default): by default four goals,
TALOS at each subject's end, yielding to the felt force (as shipped) and not (the
paper's prediction-only robot); `--all`: every mean trajectory, yielding only;
`--quick`: four short carries (1.5 m straight ahead, both ends, yielding and not).
Columns: whether TALOS fell, whether the table was lifted and released, its lowest leg
above the floor and its largest tilt while carried, its mean speed, where it was set
down against the replay's goal, its lag behind the replay (RMSE), the vertical load in
TALOS's hands, the human's mean horizontal force, QP failures and the real-time factor.

`--speedup` runs the same carries twice, side by side: in this process, then on two
local worker processes, and prints both wall times, their ratio and whether the two
gave the same rows (all but the timings).
"""

from __future__ import annotations

import time

from cli_runs import print_row, sweep_parser, sweep_rows, trajectory_names

from drake_carry.sweep.rows import RunSpec

COLUMNS = ("trajectory", "side", "lead", "fell", "lifted", "released", "clearance_m",
           "tilt_rad", "speed_mps", "set_down_m", "set_down_rad", "lag_rmse_m", "hands_fz_n",
           "human_f_n", "qp_fail", "rtf")
QUICK_GOAL = [1.5, 0.0, 0.0]  # --quick: the table carried 1.5 m straight ahead
BOTH_LEADS = ("predictor", "prediction-only")  # as shipped, and the paper's robot
TIMINGS = ("realtime_factor", "_ms", "wall")  # row keys holding these differ run to run


def _number(value, form: str) -> str:
    return "n/a" if value is None else format(value, form)


def carry_specs(args) -> list[RunSpec]:
    """The carries the arguments ask for."""
    if args.quick:
        return [RunSpec("carry", {"goal": QUICK_GOAL, "robot_side": side, "lead": lead})
                for side in (1, 2) for lead in BOTH_LEADS]
    leads = BOTH_LEADS[:1] if args.all else BOTH_LEADS
    return [RunSpec("carry", {"trajectory": name, "robot_side": side, "lead": lead})
            for name in trajectory_names(args) for side in (1, 2) for lead in leads]


def print_table(specs: list[RunSpec], rows: list[dict]) -> None:
    print_row(COLUMNS)
    for spec, r in zip(specs, rows):
        name = spec.overrides.get("trajectory", f"goal {spec.overrides.get('goal')}")
        side = spec.overrides["robot_side"]
        lead = spec.overrides["lead"]
        if r["error"]:
            print_row((name, side, lead, f"error: {r['error']}"))
            continue
        print_row((name, side, lead, r["fell"], r["lifted"], r["released"],
                   _number(r["table_clearance_min_m"], ".2f"),
                   _number(r["table_tilt_max_rad"], ".3f"),
                   f"{r['table_speed_mean_mps']:.2f}",
                   _number(r["set_down_error_m"], ".2f"),
                   _number(r["set_down_error_rad"], ".2f"),
                   _number(r["table_lag_rmse_m"], ".2f"),
                   _number(r["hand_vertical_force_mean_n"], ".0f"),
                   _number(r["human_force_mean_n"], ".0f"), r["qp_failures"],
                   f"{r['realtime_factor']:.2f}"))


def _untimed(row: dict) -> dict:
    return {k: v for k, v in row.items() if not any(t in k for t in TIMINGS)}


def speedup(specs: list[RunSpec]) -> list[dict]:
    """Run `specs` in this process, then on two local workers; print the comparison."""
    began = time.perf_counter()
    serial = sweep_rows(specs, workers=1)
    serial_s = time.perf_counter() - began
    began = time.perf_counter()
    pooled = sweep_rows(specs, workers=2)
    pooled_s = time.perf_counter() - began
    same = [_untimed(a) for a in serial] == [_untimed(b) for b in pooled]
    print("| carries | in-process (s) | 2 local workers (s) | speed-up | same rows |")
    print("|---|---|---|---|---|")
    print(f"| {len(specs)} | {serial_s:.0f} | {pooled_s:.0f} | {serial_s / pooled_s:.2f} "
          f"| {'yes' if same else 'NO'} |", flush=True)
    return pooled


def main(argv: list[str] | None = None) -> None:
    parser = sweep_parser(__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="four short carries")
    parser.add_argument("--speedup", action="store_true",
                        help="in-process, then two local workers, side by side")
    args = parser.parse_args(argv)
    specs = carry_specs(args)
    rows = speedup(specs) if args.speedup else sweep_rows(specs, args.workers, args.scheduler)
    print_table(specs, rows)


if __name__ == "__main__":
    main()
