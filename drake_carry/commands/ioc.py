"""`drake-carry ioc`: fit the table OC model's cost weights to the measured mean paths.

    drake-carry ioc [--data D] [--out LOG.csv [--resume]] [--workers N]
                    [--scheduler tcp://HOST:PORT] [--seed S]
                    [--criterion paper|timed|bars] [--model extended|...|lateral-rest|paper]
                    [--method nelder-mead|powell]
                    [--max-evals N] [--init paper|fitted|FILE] [--prior LAMBDA] [--cv]
                    [--nested-cv MODEL:LAMBDA,... [--inner-folds K]]
                    [--weights-out W.json] [--report DIR] [--json]

Every outer evaluation is appended to the `--out` CSV as it completes; after an
interruption (Ctrl-C included) the same command with `--resume` replays the logged
evaluations, checking them against the run's config and seed, and continues. The fitted
weights are printed beside the paper's Eq. 5, with per-trajectory distances under
both, and saved with `--weights-out` in the format every `--weights FILE` accepts.

`--nested-cv` fits by a recipe chosen among candidates (`ioc_nested.py`): each
candidate is these settings with its own model and prior; the one whose K-fold
cross-validation by goal (`--inner-folds`) scores best is fitted on all the data (the
weights printed and saved), and leave-one-goal-out around that whole choice reports the
procedure's error on goals it has not seen.

Weights shipped with the package: `--weights paper` (Eq. 5) stays the default of
every command; `--weights fitted` selects this command's fit (extended model, the
defaults) on the full shared data with the paper's criterion (d_xy + d_theta), and
`--weights fitted-timed` its fit with `--criterion timed --init fitted`, which also
matches the speed profile and duration.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import time
from pathlib import Path

from drake_carry.commands.common import add_data_argument, add_engine_arguments, dataset, engine
from drake_carry.errors import BadInput, CommandFailed
from drake_carry.files import atomic_write, json_safe
from drake_carry.report.ioc_fit import write_fit_report
from drake_carry.table_model.generation import GeneratorSettings
from drake_carry.table_model.ioc import (
    BARS,
    CRITERIA,
    METHODS,
    MODELS,
    IocSettings,
    cross_validate,
    fit,
    run_config,
)
from drake_carry.table_model.ioc_evaluation import InnerSolver
from drake_carry.table_model.ioc_log import EvaluationLog
from drake_carry.table_model.ioc_nested import candidate_name, nested_cross_validate
from drake_carry.table_model.ioc_summary import (
    comparison_means,
    comparison_rows,
    cross_validation_summary,
    nested_summary,
)
from drake_carry.table_model.weights import PAPER_WEIGHTS, WEIGHT_NAMES, CostWeights, load_weights


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_data_argument(parser)
    parser.add_argument("--out", help="CSV log of every evaluation (appended, resumable)")
    parser.add_argument("--resume", action="store_true", help="continue the --out log")
    add_engine_arguments(parser, "inner solves (and, with --cv, the folds' searches)")
    parser.add_argument("--seed", type=int, default=0, help="rotates the initial simplex")
    parser.add_argument("--criterion", choices=CRITERIA, default="paper",
                        help="paper: d_xy + d_theta; timed: + d_xy_time + duration error; "
                             "bars: those four, each divided by its bar ("
                             + ", ".join(f"{name} {bar:g}" for name, bar in BARS.items())
                             + ")")
    parser.add_argument("--model", choices=MODELS, default=IocSettings.model,
                        help="extended (default): also fit the running terms beyond the "
                             "paper (gamma g0-g3); jerk: and g4; trip: g0-g3 and the return "
                             "trip's time (g5); full: all but g6; reduced: g0-g5 but of the "
                             "paper's only a0, a2, b2; linear: reduced with the linear goal "
                             "distance g6 instead of g0; linear-rest: linear, and the rests "
                             "at both ends (r0, r1) fitted at every evaluation; coriolis-rest: "
                             "linear-rest and kappa, how much of the table's turn its "
                             "velocity does not follow (CostWeights.coriolis); lateral-rest: "
                             "coriolis-rest and lambda, the weight of the lateral offset in "
                             "a return trip's goal distance (CostWeights.return_lateral); "
                             "paper: the paper's nine weights")
    parser.add_argument("--method", choices=METHODS, default="nelder-mead")
    parser.add_argument("--max-evals", type=int, default=800,
                        help="outer evaluations per fit (default 800)")
    parser.add_argument("--init", default="paper",
                        help="start weights: 'paper', 'fitted', 'fitted-timed' or a JSON file")
    parser.add_argument("--step", type=float, default=IocSettings.initial_step,
                        help="initial simplex size in natural-log units")
    parser.add_argument("--restart-every", type=int, default=IocSettings.restart_every,
                        help="Nelder-Mead: restart from the best point on a fresh simplex "
                             "every N evaluations (0: never)")
    parser.add_argument("--warm-start", action="store_true",
                        help="start inner solves from the previous evaluation's solutions")
    parser.add_argument("--n-intervals", type=int, default=GeneratorSettings.n_intervals,
                        help="OC discretisation (keep the default for weights to ship)")
    parser.add_argument("--prior", type=float, default=IocSettings.prior,
                        help="strength of the pull towards the start weights in log space "
                             "(0: none)")
    parser.add_argument("--cv", action="store_true",
                        help="also leave-one-goal-out cross-validation")
    parser.add_argument("--nested-cv", metavar="MODEL:LAMBDA,...",
                        help="fit the candidate recipe (model and prior) that wins an inner "
                             "cross-validation, and estimate that choice's error by "
                             "leave-one-goal-out around it")
    parser.add_argument("--inner-folds", type=int, default=0,
                        help="--nested-cv: goal folds of the inner cross-validation "
                             "(default 0: one goal each)")
    parser.add_argument("--weights-out", help="write the fitted weights JSON here")
    parser.add_argument("--cv-out", help="--nested-cv: write its record (the folds, the "
                                         "choice, the run's config) as JSON here")
    parser.add_argument("--report", help="folder for report.txt and one PNG per trajectory")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")


def _settings(args: argparse.Namespace) -> IocSettings:
    if args.n_intervals < 2:
        raise BadInput("--n-intervals must be at least 2")
    return IocSettings(criterion=args.criterion, model=args.model, method=args.method,
                       seed=args.seed,
                       initial_weights=load_weights(args.init), initial_step=args.step,
                       restart_every=args.restart_every, prior=args.prior,
                       warm_start=args.warm_start,
                       generator=GeneratorSettings(n_intervals=args.n_intervals))


def parse_candidates(spec: str, base: IocSettings) -> list[IocSettings]:
    """`MODEL:LAMBDA,...` as settings: `base` with each model and prior."""
    candidates = []
    for item in spec.split(","):
        model, _, prior = item.strip().partition(":")
        if model not in MODELS:
            raise BadInput(f"--nested-cv: '{item}': the model must be one of "
                           f"{', '.join(MODELS)}")
        try:
            strength = float(prior) if prior else 0.0
        except ValueError:
            raise BadInput(f"--nested-cv: '{item}': the prior must be a number") from None
        candidates.append(dataclasses.replace(base, model=model, prior=strength))
    return candidates


def format_report(report: dict, fitted: CostWeights) -> str:
    lines = [f"{'weight':<16}{'paper (Eq. 5)':>15}{'fitted':>13}"]
    for name, before, after in zip(WEIGHT_NAMES, PAPER_WEIGHTS.values, fitted.values):
        lines.append(f"{name:<16}{before:>15.4g}{after:>13.4g}")
    lines.append("")
    lines.append(f"{'trajectory':<16}{'d_xy paper (m)':>16}{'fitted (m)':>12}"
                 f"{'d_theta paper (rad)':>21}{'fitted (rad)':>14}{'d_xy_time paper (m)':>21}"
                 f"{'fitted (m)':>12}{'T paper (s)':>13}{'T fitted (s)':>14}{'T human (s)':>13}")
    for r in report["rows"]:
        lines.append(f"{r['trajectory']:<16}{r['d_xy_paper']:>16.3f}{r['d_xy_fitted']:>12.3f}"
                     f"{r['d_theta_paper']:>21.3f}{r['d_theta_fitted']:>14.3f}"
                     f"{r['d_xy_time_paper']:>21.3f}{r['d_xy_time_fitted']:>12.3f}"
                     f"{r['duration_s_paper']:>13.2f}{r['duration_s_fitted']:>14.2f}"
                     f"{r['human_duration_s']:>13.2f}")
    p = report["paper"]
    lines.append(f"{'mean':<16}{p['d_xy_mean']:>16.3f}{report['d_xy_mean']:>12.3f}"
                 f"{p['d_theta_mean']:>21.3f}{report['d_theta_mean']:>14.3f}"
                 f"{p['d_xy_time_mean']:>21.3f}{report['d_xy_time_mean']:>12.3f}")
    lines.append(f"mean |duration error|: paper {100 * p['duration_abs_error_mean']:.1f} %, "
                 f"fitted {100 * report['duration_abs_error_mean']:.1f} % "
                 f"(max {100 * report['duration_abs_error_max']:.1f} %)")
    lines.append(f"{report['evaluations']} evaluations ({report['new_evaluations']} new), "
                 f"{report['inner_solves']} inner solves, {report['failures']} failed, "
                 f"{report['wall_s']:.0f} s on {report['workers']} workers")
    if "cv" in report:
        lines.append("")
        lines.append(f"{'left-out goal':<16}{'d_xy (m)':>10}{'d_theta (rad)':>15}"
                     f"{'d_xy_time (m)':>15}{'|T error| (%)':>15}")
        for fold in report["cv"]["folds"]:
            lines.append(f"{fold['goal']:<16}{fold['d_xy_mean']:>10.3f}"
                         f"{fold['d_theta_mean']:>15.3f}{fold['d_xy_time_mean']:>15.3f}"
                         f"{100 * fold['duration_abs_error_mean']:>15.1f}")
        cv = report["cv"]
        lines.append(f"{'mean':<16}{cv['d_xy_mean']:>10.3f}{cv['d_theta_mean']:>15.3f}"
                     f"{cv['d_xy_time_mean']:>15.3f}"
                     f"{100 * cv['duration_abs_error_mean']:>15.1f}")
    if "nested_cv" in report:
        lines += ["", *format_nested(report["nested_cv"])]
    return "\n".join(lines)


def format_nested(nested: dict) -> list[str]:
    """The outer folds (the recipe chosen without each goal, its error there), their
    means and spreads, and the recipe chosen on all the data."""
    lines = [f"{'left-out goal':<16}{'chosen recipe':<24}{'d_xy (m)':>10}{'d_theta (rad)':>15}"
             f"{'d_xy_time (m)':>15}{'|T error| (%)':>15}"]
    for fold in nested["folds"]:
        lines.append(f"{fold['goal']:<16}{fold['chosen']:<24}{fold['d_xy_mean']:>10.3f}"
                     f"{fold['d_theta_mean']:>15.3f}{fold['d_xy_time_mean']:>15.3f}"
                     f"{100 * fold['duration_abs_error_mean']:>15.1f}")
    for stat in ("mean", "std"):
        lines.append(f"{stat:<40}{nested[f'd_xy_{stat}']:>10.3f}"
                     f"{nested[f'd_theta_{stat}']:>15.3f}{nested[f'd_xy_time_{stat}']:>15.3f}"
                     f"{100 * nested[f'duration_abs_error_{stat}']:>15.1f}")
    choice = nested["selection"]
    if not choice["errors"]:
        lines.append("one candidate recipe, fitted on all the data: " + choice["chosen"])
        return lines
    lines.append("recipe chosen on all the data: " + choice["chosen"] + " (inner CV error per "
                 "trajectory: " + ", ".join(f"{name} {error:.4f}" for name, error
                                            in choice["errors"].items()) + ")")
    return lines


def run(args: argparse.Namespace) -> tuple[dict, str]:
    began = time.perf_counter()
    settings = _settings(args)
    trajectories = dataset(args).trajectories()
    config = run_config(settings, trajectories)
    progress = not args.quiet
    candidates = parse_candidates(args.nested_cv, settings) if args.nested_cv else []
    if candidates and args.cv:
        raise BadInput("--cv and --nested-cv are two cross-validations: ask for one")
    if args.cv_out and not candidates:
        raise BadInput("--cv-out records a --nested-cv run: ask for one")
    if candidates:
        config["nested"] = {"candidates": [candidate_name(c) for c in candidates],
                            "inner_folds": args.inner_folds}
    nested = None
    with engine(args) as runs, EvaluationLog(args.out, config, args.resume) as log:
        solver = InnerSolver(settings.generator, runs)
        if candidates:
            outer, selection = nested_cross_validate(trajectories, candidates, solver, log,
                                                     args.max_evals, args.inner_folds)
            nested, result = nested_summary(outer, selection), selection.fit
        else:
            result = fit(trajectories, settings, solver, log, args.max_evals,
                         progress=progress)
        fitted = solver.solve(result.weights, trajectories)
        paper = solver.solve(PAPER_WEIGHTS, trajectories)
        folds = (cross_validate(trajectories, settings, solver, log, args.max_evals, progress)
                 if args.cv else [])
    report: dict = {**result.weights.as_dict(), **comparison_means(fitted),
                    "criterion": settings.criterion, "criterion_value": result.criterion,
                    "evaluations": result.evaluations,
                    "new_evaluations": result.new_evaluations,
                    "inner_solves": solver.solves,
                    "inner_iterations": result.inner_iterations,
                    "failures": result.failures + sum(f.fit.failures for f in folds),
                    "workers": solver.engine.workers, "paper": comparison_means(paper),
                    "rows": comparison_rows(paper, fitted)}
    if folds:
        report["cv"] = cross_validation_summary(folds)
    if nested is not None:
        report["nested_cv"] = nested
    report["wall_s"] = time.perf_counter() - began
    text = format_report(report, result.weights)
    if args.weights_out:
        result.weights.save(args.weights_out)
        report["weights_out"] = args.weights_out
    if args.cv_out and nested is not None:
        record = {"config": config, "max_evaluations": args.max_evals,
                  "weights": result.weights.as_dict(), **nested}
        with atomic_write(args.cv_out) as stream:
            json.dump(json_safe(record), stream, indent=1)
            stream.write("\n")
        report["cv_out"] = args.cv_out
    if args.report:
        write_fit_report(Path(args.report), text, paper, fitted)
        report["report"] = args.report
    failed = [c.measured.name for c in fitted if not c.generated.success]
    if failed:
        raise CommandFailed(f"the fitted weights fail on {', '.join(failed)}", report)
    return report, text
