"""Arguments and lookups shared by several subcommands."""

from __future__ import annotations

import argparse

from drake_carry.data import Dataset
from drake_carry.table_model.weights import CostWeights, load_weights


def add_data_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--data", default=None,
                        help="a dataset folder in the public layout (default: "
                             "$DRAKE_CARRY_DATA, then the copy embedded in the package)")


def add_weights_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--weights", default="paper",
                        help="'paper' (Eq. 5, the default), 'fitted' or 'fitted-timed' "
                             "(the shipped IOC fits) or a JSON file "
                             "{\"alpha\": [5], \"beta\": [4]}")


def dataset(args: argparse.Namespace) -> Dataset:
    return Dataset(args.data)


def weights(args: argparse.Namespace) -> CostWeights:
    return load_weights(args.weights)


def add_replayed_role_arguments(parser: argparse.ArgumentParser, scenario_file: str) -> None:
    """Data, weights and the `ReplayedRole` flags of `follow` and `carry` (unset flags keep
    diagrams/<scenario_file>.yaml's values)."""
    add_data_argument(parser)
    add_weights_argument(parser)
    parser.set_defaults(weights=None)
    parser.add_argument("--trajectory", help=f"the mean carriage to replay (default from "
                                             f"diagrams/{scenario_file}.yaml)")
    parser.add_argument("--robot-side", type=int, choices=(1, 2),
                        help="the subject whose place TALOS takes")
    parser.add_argument("--n0", type=int, help="measured table poses the predictor fits")
    parser.add_argument("--noc", type=int, help="predictor nodes in all (N_OC > N0)")
    parser.add_argument("--config", help="NMPC walking config: carry (default), fast, paper "
                                         "or a YAML file")
    parser.add_argument("--html", help="write a self-contained Meshcat replay here")


def replayed_role(args: argparse.Namespace, schema, scenario_file: str):
    """The scenario from diagrams/<scenario_file>.yaml with the role flags applied."""
    from drake_carry.scenarios import load_scenario

    scenario = load_scenario(schema, scenario_file)
    overrides = {"trajectory": args.trajectory, "robot_side": args.robot_side, "n0": args.n0,
                 "n_oc": args.noc, "weights": args.weights, "walking_config": args.config}
    for name, value in overrides.items():
        if value is not None:
            setattr(scenario, name, value)
    return scenario
