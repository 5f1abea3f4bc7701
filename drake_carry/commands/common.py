"""Arguments and lookups shared by several subcommands."""

from __future__ import annotations

import argparse

from drake_carry.data import Dataset
from drake_carry.table_model.weights import CostWeights, load_weights


def add_data_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--data", default=None,
                        help="dataset folder (default: $DRAKE_CARRY_DATA, then "
                             "../shared/data/carriage beside the repository)")


def add_weights_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--weights", default="paper",
                        help="'paper' (Eq. 5, the default), 'fitted' or 'fitted-timed' "
                             "(the shipped IOC fits) or a JSON file "
                             "{\"alpha\": [5], \"beta\": [4]}")


def dataset(args: argparse.Namespace) -> Dataset:
    return Dataset(args.data)


def weights(args: argparse.Namespace) -> CostWeights:
    return load_weights(args.weights)
