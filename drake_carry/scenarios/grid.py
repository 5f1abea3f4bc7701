"""Sweep grids: a YAML file of scenario settings to vary, expanded to one run per
combination.

    scenario: carry                      # stand, walk, follow or carry
    grid:                                # dotted setting -> the values it takes
      trajectory: [all]                  # `all`: every trajectory of the data
      robot_side: [1, 2]
      partner.max_force_n: [30.0, 40.0, 60.0]

The runs are the cartesian product of the axes, the first axis varying slowest. Every
value is checked as `--set` checks it (an unknown key, a wrong type) and every run with
its scenario's `validate()`, before anything runs: a bad grid raises `BadInput` naming
the file and the key.
"""

from __future__ import annotations

import itertools
import os
from dataclasses import dataclass, fields
from typing import Any

import yaml  # a dependency of drake

from drake_carry.errors import BadInput
from drake_carry.scenarios.carry import CarryScenario
from drake_carry.scenarios.follow import FollowScenario
from drake_carry.scenarios.settings import load_scenario, with_overrides
from drake_carry.scenarios.stand import StandScenario
from drake_carry.scenarios.walk import WalkScenario
from drake_carry.study.data import Dataset
from drake_carry.yaml_files import user_text

SCENARIOS: dict[str, type] = {"stand": StandScenario, "walk": WalkScenario,
                              "follow": FollowScenario, "carry": CarryScenario}
ALL_TRAJECTORIES = "all"
GRID_KEYS = ("scenario", "grid")


@dataclass(frozen=True)
class Grid:
    """A scenario, the settings it varies (in the file's order) and the runs' overrides."""

    scenario: str
    axes: dict[str, list[Any]]
    runs: list[dict[str, Any]]


def _axis(name: str, values: Any, schema: type, data: Dataset, where: str) -> list[Any]:
    if not isinstance(values, list) or not values:
        raise BadInput(f"{where}: grid axis '{name}' must be a non-empty list of values, "
                       f"got {values!r}")
    if name == "trajectory" and "trajectory" in {f.name for f in fields(schema)}:
        known = data.names()
        values = [v for value in values for v in (known if value == ALL_TRAJECTORIES
                                                  else [value])]
        unknown = [v for v in values if v not in known]
        if unknown:
            raise BadInput(f"{where}: grid axis 'trajectory': no trajectory {unknown[0]!r} "
                           f"in {data.label}")
    return values


def load_grid(path: str | os.PathLike, data: Dataset) -> Grid:
    """The grid file at `path`, checked and expanded (`trajectory: [all]` from `data`)."""
    where = str(path)
    try:
        document = yaml.safe_load(user_text(path, "grid"))
    except yaml.YAMLError as error:
        raise BadInput(f"{where}: not valid YAML ({error})") from None
    if not isinstance(document, dict):
        raise BadInput(f"{where}: expected a mapping with keys {', '.join(GRID_KEYS)}")
    extra = [key for key in document if key not in GRID_KEYS]
    if extra or "scenario" not in document or "grid" not in document:
        raise BadInput(f"{where}: unknown key '{extra[0]}'" if extra else
                       f"{where}: needs both 'scenario' and 'grid'")
    name = document["scenario"]
    if name not in SCENARIOS:
        raise BadInput(f"{where}: unknown scenario {name!r} (known: {', '.join(SCENARIOS)})")
    schema, axes = SCENARIOS[name], document["grid"]
    if not isinstance(axes, dict) or not axes:
        raise BadInput(f"{where}: 'grid' must map at least one setting to its values")
    defaults = load_scenario(schema, name)
    expanded = {}
    for key, values in axes.items():
        expanded[key] = _axis(str(key), values, schema, data, where)
        for value in expanded[key]:
            with_overrides(defaults, {key: value}, f"{where}: grid")
    runs = [dict(zip(expanded, combination))
            for combination in itertools.product(*expanded.values())]
    for run in runs:
        try:
            with_overrides(defaults, run, f"{where}: grid").validate()
        except BadInput as error:
            raise BadInput(f"{where}: the run {run}: {error}") from None
    return Grid(name, expanded, runs)
