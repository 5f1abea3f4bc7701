"""Arguments and lookups shared by several subcommands."""

from __future__ import annotations

import argparse
from typing import Any, Sequence, TypeVar

import yaml  # a dependency of drake

from drake_carry.errors import BadInput
from drake_carry.study.data import Dataset
from drake_carry.sweep.engine import SCHEDULER_VARIABLE, Engine, engine_for
from drake_carry.table_model.weights import CostWeights, load_weights

S = TypeVar("S")


def add_data_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--data", default=None,
                        help="a dataset folder in the public layout (default: "
                             "$DRAKE_CARRY_DATA, then the copy embedded in the package)")


def add_weights_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--weights", default="paper",
                        help="'paper' (Eq. 5, the default), 'fitted', 'fitted-timed' or "
                             "'fitted-cv' (the shipped IOC fits) or a JSON file "
                             "{\"alpha\": [5], \"beta\": [4](, \"gamma\": [7])}")


def add_engine_arguments(parser: argparse.ArgumentParser, what: str) -> None:
    """`--workers` and `--scheduler`: where the command's independent `what` run."""
    parser.add_argument("--workers", type=int, default=None,
                        help=f"local processes for the {what} (default: all cores; 1: in "
                             "this process)")
    parser.add_argument("--scheduler", metavar="tcp://HOST:PORT", default=None,
                        help=f"run the {what} on this Dask scheduler's workers instead "
                             f"(default: ${SCHEDULER_VARIABLE} if set)")


def engine(args: argparse.Namespace) -> Engine:
    """The engine `--workers` and `--scheduler` ask for (a context manager)."""
    return engine_for(args.workers, args.scheduler)


def dataset(args: argparse.Namespace) -> Dataset:
    return Dataset(args.data)


def weights(args: argparse.Namespace) -> CostWeights:
    return load_weights(args.weights)


def add_scenario_arguments(parser: argparse.ArgumentParser, scenario_file: str) -> None:
    """`--scenario`, `--html` and `--quiet`, shared by every scenario command. A flag of a
    scenario command defaults to None: unset, it keeps the scenario file's value."""
    parser.add_argument("--scenario", metavar="FILE.yaml",
                        help=f"settings over diagrams/{scenario_file}.yaml (any of its keys)")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="one setting over the files, by its dotted name, its value in "
                             "YAML (--set partner.max_force_n=30; repeatable)")
    parser.add_argument("--html", help="write a self-contained Meshcat replay here")
    parser.add_argument("--quiet", action="store_true",
                        help="no progress bar (it shows on a terminal only, on stderr)")


def parse_settings(items: Sequence[str]) -> dict[str, Any]:
    """`--set KEY=VALUE` items as {dotted name: value parsed as YAML}."""
    settings = {}
    for item in items:
        name, equals, text = item.partition("=")
        if not equals or not name:
            raise BadInput(f"--set {item}: expected KEY=VALUE (partner.max_force_n=30)")
        try:
            settings[name] = yaml.safe_load(text)
        except yaml.YAMLError:
            raise BadInput(f"--set {item}: the value is not YAML") from None
    return settings


def scenario_from(args: argparse.Namespace, schema: type[S], scenario_file: str,
                  overrides: dict[str, Any]) -> S:
    """diagrams/<scenario_file>.yaml, then `--scenario`'s file, then `--set`, then the
    flags that were given: `overrides` maps a dotted field name (`partner.max_force_n`)
    to a flag's value, None when unset."""
    from drake_carry.scenarios.settings import load_scenario, with_overrides

    scenario = with_overrides(load_scenario(schema, scenario_file, args.scenario),
                              parse_settings(args.set), "--set")
    for name, value in overrides.items():
        if value is not None:
            *parents, field = name.split(".")
            target = scenario
            for parent in parents:
                target = getattr(target, parent)
            setattr(target, field, value)
    return scenario


def add_replayed_role_arguments(parser: argparse.ArgumentParser, scenario_file: str) -> None:
    """Data, weights, the scenario file and the `ReplayedRole` flags of `follow` and `carry`."""
    add_scenario_arguments(parser, scenario_file)
    add_data_argument(parser)
    add_weights_argument(parser)
    parser.set_defaults(weights=None)
    parser.add_argument("--trajectory", help=f"the mean carriage to replay (default from "
                                             f"diagrams/{scenario_file}.yaml)")
    parser.add_argument("--robot-side", type=int, choices=(1, 2),
                        help="the subject whose place TALOS takes")
    parser.add_argument("--n0", type=int, help="measured table poses the predictor fits")
    parser.add_argument("--noc", type=int, help="predictor nodes in all (N_OC > N0)")
    parser.add_argument("--config", help=f"NMPC walking config (default from diagrams/"
                                         f"{scenario_file}.yaml): carry, carry_low, fast, "
                                         f"paper, stride, stride_low or a YAML file")


def replayed_role(args: argparse.Namespace, schema: type[S], scenario_file: str,
                  overrides: dict[str, Any] | None = None) -> S:
    """The scenario with the role flags (and the command's own `overrides`) applied."""
    role = {"trajectory": args.trajectory, "robot_side": args.robot_side, "n0": args.n0,
            "n_oc": args.noc, "weights": args.weights, "walking_config": args.config}
    return scenario_from(args, schema, scenario_file, {**role, **(overrides or {})})


def add_replay_size(args: argparse.Namespace, report: dict, result) -> None:
    """With `--html`, the replay's size (bytes) in the report."""
    if args.html:
        report["html_bytes"] = result.html_bytes
