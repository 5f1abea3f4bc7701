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

from cli_runs import command_report, print_row, trajectory_sweep

from drake_carry.commands import carry

COLUMNS = ("trajectory", "side", "yields", "fell", "speed_mps", "goal_err_m",
           "goal_err_rad", "lag_rmse_m", "human_f_n", "hands_f_n", "qp_fail", "rtf")


def main(argv: list[str] | None = None) -> None:
    args, names = trajectory_sweep(__doc__.splitlines()[0], argv)
    modes = (True,) if args.all else (True, False)
    print_row(COLUMNS)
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
                print_row(values)


if __name__ == "__main__":
    main()
