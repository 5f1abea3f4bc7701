"""Benchmark: TALOS and the simulated human handling the table.

    .venv/bin/python benchmarks/bench_carry.py [--all]

One `drake-carry carry` per row (the whole task: grasp, lift, carry, set down,
release): by default four goals, TALOS at each subject's end, yielding to the felt force
(as shipped) and not (the paper's prediction-only robot); `--all`: every mean
trajectory, yielding only. Columns: whether TALOS fell, whether the table was lifted and
released, its lowest leg above the floor and its largest tilt while carried, its mean
speed, where it was set down against the replay's goal, its lag behind the replay
(RMSE), the vertical load in TALOS's hands, the human's mean horizontal force, QP
failures and the real-time factor.
"""

from __future__ import annotations

from cli_runs import command_report, print_row, trajectory_sweep

from drake_carry.commands import carry

COLUMNS = ("trajectory", "side", "yields", "fell", "lifted", "released", "clearance_m",
           "tilt_rad", "speed_mps", "set_down_m", "set_down_rad", "lag_rmse_m", "hands_fz_n",
           "human_f_n", "qp_fail", "rtf")


def _number(value, form: str) -> str:
    return "n/a" if value is None else format(value, form)


def main(argv: list[str] | None = None) -> None:
    args, names = trajectory_sweep(__doc__.splitlines()[0], argv)
    modes = (True,) if args.all else (True, False)
    print_row(COLUMNS)
    for name in names:
        for side in (1, 2):
            for yields in modes:
                argv = ["--trajectory", name, "--robot-side", str(side)]
                r = command_report(carry, argv + ([] if yields else ["--no-yield"]))
                values = (name, side, yields, r["fell"], r["lifted"], r["released"],
                          _number(r["table_clearance_min_m"], ".2f"),
                          _number(r["table_tilt_max_rad"], ".3f"),
                          f"{r['table_speed_mean_mps']:.2f}",
                          _number(r["set_down_error_m"], ".2f"),
                          _number(r["set_down_error_rad"], ".2f"),
                          _number(r["table_lag_rmse_m"], ".2f"),
                          _number(r["hand_vertical_force_mean_n"], ".0f"),
                          _number(r["human_force_mean_n"], ".0f"), r["qp_failures"],
                          f"{r['realtime_factor']:.2f}")
                print_row(values)


if __name__ == "__main__":
    main()
