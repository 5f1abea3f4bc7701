"""Benchmark: TALOS following replayed carriages, led by the table predictor.

    .venv/bin/python benchmarks/bench_follow.py [--all]

One `drake-carry follow` per row (by default four goals, TALOS in each subject's
place; `--all`: every mean trajectory): whether TALOS fell, how far its CoM lagged
behind its grip spot beside the measured table (RMSE, max, at the end), how far from
the subject it replaces, its walking speeds, failures and the real-time factor.
"""

from __future__ import annotations

import argparse

from cli_runs import command_report

from drake_carry.commands import follow
from drake_carry.study.data import Dataset

DEFAULT_TRAJECTORIES = ("d2_p7_jaune_1", "d1_p4_gris_1", "d1_p6_jaune_2", "d3_p7_gris_2")
COLUMNS = ("trajectory", "side", "fell", "grip_rmse_m", "grip_max_m", "grip_end_m",
           "partner_rmse_m", "speed_2s", "qp_fail", "pred_fail", "pred_ms", "rtf")


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--all", action="store_true", help="every mean trajectory")
    args = parser.parse_args(argv)
    names = Dataset().names() if args.all else DEFAULT_TRAJECTORIES
    print(" ".join(f"{c:>14}" for c in COLUMNS), flush=True)
    for name in names:
        for side in (1, 2):
            r = command_report(follow, ["--trajectory", name, "--robot-side", str(side)])
            values = (name, side, r["fell"], f"{r['grip_gap_rmse_m']:.2f}",
                      f"{r['grip_gap_max_m']:.2f}", f"{r['grip_gap_final_m']:.2f}",
                      f"{r['partner_gap_rmse_m']:.2f}", f"{r['sustained_speed_mps']:.2f}",
                      r["qp_failures"], r["predictor_failures"],
                      f"{r['prediction_ms_median']:.2f}", f"{r['realtime_factor']:.2f}")
            print(" ".join(f"{str(v):>14}" for v in values), flush=True)


if __name__ == "__main__":
    main()
