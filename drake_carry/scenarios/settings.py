"""Scenario settings: the shipped diagrams/*.yaml, loaded into each scenario's dataclass,
with a user's YAML file over them."""

import os
from typing import TypeVar

from drake_carry.yaml_files import load_typed, resource_text, user_text

DIAGRAMS_PACKAGE = "drake_carry.diagrams"  # the repository's diagrams/, installed with the package
S = TypeVar("S")


def load_scenario(schema: type[S], name: str, user_file: str | os.PathLike | None = None) -> S:
    """The scenario dataclass `schema` from diagrams/<name>.yaml (the defaults), with the
    settings of a user's YAML file over them if given."""
    scenario = load_typed(schema, resource_text(DIAGRAMS_PACKAGE, f"{name}.yaml"),
                          f"diagrams/{name}.yaml")
    if user_file is None:
        return scenario
    return load_typed(schema, user_text(user_file, "scenario file"), str(user_file),
                      defaults=scenario)
