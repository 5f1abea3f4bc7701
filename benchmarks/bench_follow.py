"""Benchmark: TALOS following replayed carriages, led by the table predictor.

    .venv/bin/python benchmarks/bench_follow.py [--all] [--workers N] [--scheduler ADDR]

One `drake-carry follow` per row (by default four goals, TALOS in each subject's
place; `--all`: every mean trajectory), run on the sweep engine (all local cores by
default): whether TALOS fell, how far its CoM lagged behind its grip spot beside the
measured table (RMSE, max, at the end), how far from the subject it replaces, its
walking speeds, failures and the real-time factor.
"""

from __future__ import annotations

from cli_runs import print_row, sweep_parser, sweep_rows, trajectory_names

from drake_carry.sweep.rows import RunSpec

COLUMNS = ("trajectory", "side", "fell", "grip_rmse_m", "grip_max_m", "grip_end_m",
           "partner_rmse_m", "speed_2s", "qp_fail", "pred_fail", "pred_ms", "rtf")


def main(argv: list[str] | None = None) -> None:
    args = sweep_parser(__doc__.splitlines()[0]).parse_args(argv)
    specs = [RunSpec("follow", {"trajectory": name, "robot_side": side})
             for name in trajectory_names(args) for side in (1, 2)]
    print_row(COLUMNS)
    for spec, r in zip(specs, sweep_rows(specs, args.workers, args.scheduler)):
        name, side = spec.overrides["trajectory"], spec.overrides["robot_side"]
        if r["error"]:
            print_row((name, side, f"error: {r['error']}"))
            continue
        print_row((name, side, r["fell"], f"{r['grip_gap_rmse_m']:.2f}",
                   f"{r['grip_gap_max_m']:.2f}", f"{r['grip_gap_final_m']:.2f}",
                   f"{r['partner_gap_rmse_m']:.2f}", f"{r['sustained_speed_mps']:.2f}",
                   r["qp_failures"], r["predictor_failures"],
                   f"{r['prediction_ms_median']:.2f}", f"{r['realtime_factor']:.2f}"))


if __name__ == "__main__":
    main()
