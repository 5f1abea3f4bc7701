"""Scenario settings: the shipped diagrams/*.yaml, loaded into each scenario's dataclass,
with a user's YAML file and single settings (dotted names) over them."""

import os
from typing import Any, Mapping, TypeVar

import yaml  # a dependency of drake

from drake_carry.errors import BadInput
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


def nested(overrides: Mapping[str, Any], where: str) -> dict:
    """Dotted settings as nested mappings: `{"partner.max_force_n": 30}` ->
    `{"partner": {"max_force_n": 30}}`; `BadInput` if a name is both a value and a section."""
    tree: dict = {}
    for name, value in overrides.items():
        *parents, leaf = name.split(".")
        node = tree
        for parent in parents:
            node = node.setdefault(parent, {})
            if not isinstance(node, dict):
                raise BadInput(f"{where}: '{name}' sets inside '{parent}', which is also "
                               "given a value")
        if leaf in node:
            raise BadInput(f"{where}: '{name}' is given twice")
        node[leaf] = value
    return tree


def with_overrides(scenario: S, overrides: Mapping[str, Any], where: str) -> S:
    """A copy of `scenario` with the dotted settings `overrides` replaced, typed and
    checked as a YAML file's keys are (`BadInput` naming an unknown key or a wrong type);
    `scenario` itself if there are none."""
    if not overrides:
        return scenario
    text = yaml.safe_dump(nested(overrides, where))
    return load_typed(type(scenario), text, where, defaults=scenario)
