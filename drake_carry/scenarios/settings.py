"""Scenario settings: the shipped diagrams/*.yaml, loaded into each scenario's dataclass,
with a user's YAML file and single settings (dotted names) over them."""

import dataclasses
import math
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


def check_numbers(settings: Any, prefix: str = "") -> None:
    """Raise `BadInput` naming the dotted key (`partner.stiffness_n_per_m`, `goal[1]`) of
    the first NaN, or infinity, in the dataclass `settings`, its nested dataclasses and
    their lists of numbers (a field with `metadata={"inf_allowed": True}` may be +-inf),
    then run each nested dataclass's own `validate()`, if it has one (its `ValueError` as
    `BadInput`)."""
    for field in dataclasses.fields(settings):
        key, value = f"{prefix}{field.name}", getattr(settings, field.name)
        if dataclasses.is_dataclass(value):
            check_numbers(value, f"{key}.")
            if hasattr(value, "validate"):
                try:
                    value.validate()
                except ValueError as error:
                    raise BadInput(str(error)) from None
            continue
        numbers = ([(f"{key}[{i}]", v) for i, v in enumerate(value)]
                   if isinstance(value, list) else [(key, value)])
        for where, number in numbers:
            if not isinstance(number, float) or math.isfinite(number):
                continue
            if math.isnan(number) or not field.metadata.get("inf_allowed"):
                raise BadInput(f"{where} must be a finite number, got {number}")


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
