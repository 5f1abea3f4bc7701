"""Benchmark: TALOS following replayed carriages, led by the table predictor.

    .venv/bin/python benchmarks/bench_follow.py [--all]

One `drake-carry follow` per row (by default four goals, TALOS in each subject's
place; `--all`: every mean trajectory): whether TALOS fell, how far its CoM lagged
behind its grip spot beside the measured table (RMSE, max, at the end), how far from
the subject it replaces, its walking speeds, failures and the real-time factor.
"""

from __future__ import annotations

from cli_runs import command_report, print_row, trajectory_sweep

from drake_carry.commands import follow

COLUMNS = ("trajectory", "side", "fell", "grip_rmse_m", "grip_max_m", "grip_end_m",
           "partner_rmse_m", "speed_2s", "qp_fail", "pred_fail", "pred_ms", "rtf")


def main(argv: list[str] | None = None) -> None:
    args, names = trajectory_sweep(__doc__.splitlines()[0], argv)
    print_row(COLUMNS)
    for name in names:
        for side in (1, 2):
            r = command_report(follow, ["--trajectory", name, "--robot-side", str(side)])
            values = (name, side, r["fell"], f"{r['grip_gap_rmse_m']:.2f}",
                      f"{r['grip_gap_max_m']:.2f}", f"{r['grip_gap_final_m']:.2f}",
                      f"{r['partner_gap_rmse_m']:.2f}", f"{r['sustained_speed_mps']:.2f}",
                      r["qp_failures"], r["predictor_failures"],
                      f"{r['prediction_ms_median']:.2f}", f"{r['realtime_factor']:.2f}")
            print_row(values)


if __name__ == "__main__":
    main()
