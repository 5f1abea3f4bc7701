"""Benchmark: pro-activity, the four lead strategies side by side.

    .venv/bin/python benchmarks/bench_proactivity.py [--all | --quick] [--out FILE]
                                                     [--set KEY=VALUE --out FILE]
                                                     [--workers N] [--scheduler ADDR]

Four trajectories (`--all`: every mean trajectory, 112 carries; `--quick`: one, 8) x
TALOS at either end x `carry --lead` predictor, reactive, prediction-only and oracle,
on the sweep engine (all local cores by default). The rows go to `--out` as they arrive (default
docs/results/proactivity.csv, which `drake-carry report --out docs/results` reads
back): an interrupted run resumes. `--set KEY=VALUE` (repeatable, as `drake-carry carry
--set`) sweeps a variant of the shipped settings; its rows need their own `--out`.
Prints, per strategy, the runs, falls and failures, the runs at the humans' pace, the
turning carriages on their heading and the medians of the human's effort and the table's
lag (`report.proactivity`), then one line per run.
"""

from __future__ import annotations

from cli_runs import print_row, sweep_parser, trajectory_names

from drake_carry.commands.common import parse_settings
from drake_carry.errors import BadInput
from drake_carry.report.proactivity import (
    ROWS_FILE,
    carry_scenario,
    leads_markdown,
    proactivity_rows,
    proactivity_specs,
    summarise_leads,
)
from drake_carry.study.data import Dataset
from drake_carry.sweep.engine import engine_for

QUICK_TRAJECTORY = "d2_p7_jaune_1"
REPORT_ROWS = f"docs/results/{ROWS_FILE}"  # the shipped settings' rows, the report's
RUN_COLUMNS = ("trajectory", "side", "lead", "fell", "qp_fail", "pred_fail", "human_f_n",
               "work_j_per_m", "limit_frac", "lag_rmse_m", "speed_mps", "replay_mps",
               "goal_rad")
RUN_KEYS = ("fell", "qp_failures", "predictor_failures", "human_force_mean_n",
            "human_work_per_m_j", "human_force_limit_fraction", "table_lag_rmse_m",
            "table_speed_mean_mps", "replay_speed_mean_mps", "table_goal_error_rad")


def _cell(value) -> str:
    return f"{value:.2f}" if isinstance(value, float) else str(value)


def main(argv: list[str] | None = None) -> None:
    parser = sweep_parser(__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help=f"{QUICK_TRAJECTORY} only")
    parser.add_argument("--out", help=f"the rows' CSV (resumed if it exists; default "
                                      f"{REPORT_ROWS}, the report's)")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="a setting over the shipped carry.yaml, its value in YAML "
                             "(repeatable; needs --out)")
    args = parser.parse_args(argv)
    if args.set and not args.out:
        parser.error("--set sweeps a variant: give its rows their own --out")
    names = [QUICK_TRAJECTORY] if args.quick else trajectory_names(args)
    try:  # a bad setting stops here, naming its key, before any run (exit status 2)
        specs = proactivity_specs(names, settings=parse_settings(args.set))
        carry_scenario(specs[0])
    except BadInput as error:
        parser.error(str(error))
    with engine_for(args.workers, args.scheduler) as engine:
        rows, _ = proactivity_rows(specs, Dataset(), engine, args.out or REPORT_ROWS,
                                   progress=True)
    print(leads_markdown(summarise_leads(rows)), end="\n\n")
    print_row(RUN_COLUMNS)
    for r in rows:
        cells = [f"error: {r['error']}"] if r["error"] else [_cell(r.get(k)) for k in RUN_KEYS]
        print_row((r["trajectory"], r["robot_side"], r["lead"], *cells))


if __name__ == "__main__":
    main()
