"""Benchmark: TALOS and the simulated human carrying the table.

    .venv/bin/python benchmarks/bench_carry.py [--all]

One `drake-carry carry` per row: by default four goals, TALOS at each subject's end,
yielding to the felt force (as shipped) and not (the paper's prediction-only robot);
`--all`: every mean trajectory, yielding only. Columns: whether TALOS fell, the
table's mean speed, its distance and heading error from the replay's goal at the end,
its lag behind the replay (RMSE), the human's and the hands' mean horizontal forces,
QP failures and the real-time factor.
"""

from __future__ import annotations

import argparse

from cli_runs import command_report

from drake_carry.commands import carry
from drake_carry.study.data import Dataset

DEFAULT_TRAJECTORIES = ("d2_p7_jaune_1", "d1_p4_gris_1", "d1_p6_jaune_2", "d3_p7_gris_2")
COLUMNS = ("trajectory", "side", "yields", "fell", "speed_mps", "goal_err_m",
           "goal_err_rad", "lag_rmse_m", "human_f_n", "hands_f_n", "qp_fail", "rtf")


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--all", action="store_true", help="every mean trajectory")
    args = parser.parse_args(argv)
    names = Dataset().names() if args.all else DEFAULT_TRAJECTORIES
    modes = (True,) if args.all else (True, False)
    print(" ".join(f"{c:>14}" for c in COLUMNS), flush=True)
    for name in names:
        for side in (1, 2):
            for yields in modes:
                argv = ["--trajectory", name, "--robot-side", str(side)]
                r = command_report(carry, argv + ([] if yields else ["--no-yield"]))
                values = (name, side, yields, r["fell"], f"{r['table_speed_mean_mps']:.2f}",
                          f"{r['table_goal_error_m']:.2f}", f"{r['table_goal_error_rad']:.2f}",
                          f"{r['table_lag_rmse_m']:.2f}",
                          f"{r['human_horizontal_force_mean_n']:.0f}",
                          f"{r['hand_horizontal_force_mean_n']:.0f}", r["qp_failures"],
                          f"{r['realtime_factor']:.2f}")
                print(" ".join(f"{str(v):>14}" for v in values), flush=True)


if __name__ == "__main__":
    main()
