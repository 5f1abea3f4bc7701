"""A property test: a random bad number in a user's scenario YAML (NaN, infinity, a negative
gain, a share above 1) exits 2 naming its dotted key, before any diagram is built or any
file written. The keys are every number of the shipped scenarios' dataclasses."""

import dataclasses
import math

import numpy as np
import pytest
import yaml

from drake_carry.cli import main
from drake_carry.commands import carry, follow, stand, walk
from drake_carry.scenarios.carry import CarryScenario
from drake_carry.scenarios.follow import FollowScenario
from drake_carry.scenarios.settings import load_scenario
from drake_carry.scenarios.stand import StandScenario
from drake_carry.scenarios.walk import WalkScenario

# command: its settings, its command module and the builder that module calls.
SCENARIOS = {"carry": (CarryScenario, carry, "build_carry_diagram"),
             "follow": (FollowScenario, follow, "build_follow_diagram"),
             "stand": (StandScenario, stand, "build_stand_diagram"),
             "walk": (WalkScenario, walk, "build_walk_diagram")}
OUTPUTS = {"carry": ("--html", "--log", "--plots"), "follow": ("--html", "--csv", "--plots"),
           "stand": ("--html",), "walk": ("--html", "--csv")}  # what each could write
SHARES = {"partner.load_share", "handling.set_down_grip"}  # fractions, in [0, 1]
INF_ALLOWED = {"partner.max_force_n", "partner.max_couple_force_n"}  # .inf: no limit
# Numbers of either sign: a direction's and a goal's components. Every other number whose
# default is >= 0 must be >= 0.
SIGNED = {*(f"push_direction[{i}]" for i in range(3)), *(f"goal[{i}]" for i in range(3))}
N_CASES = 60


def defaults(command: str):
    """The shipped scenario (carry's with a goal, none by default, to put bad numbers in)."""
    scenario = load_scenario(SCENARIOS[command][0], command)
    return dataclasses.replace(scenario, goal=[3.0, 1.0, 0.5]) if command == "carry" else scenario


def numbers(settings, prefix: str = "", path: tuple = ()):
    """(dotted key, path of field names and list indices, value) of every number in a
    settings dataclass, its nested dataclasses and its lists."""
    for field in dataclasses.fields(settings):
        key, value = f"{prefix}{field.name}", getattr(settings, field.name)
        if dataclasses.is_dataclass(value):
            yield from numbers(value, f"{key}.", (*path, field.name))
        elif isinstance(value, list):
            for i, item in enumerate(value):
                yield f"{key}[{i}]", (*path, field.name, i), item
        elif isinstance(value, (int, float)) and not isinstance(value, bool):
            yield key, (*path, field.name), value


def user_mapping(settings, path: tuple, value) -> dict:
    """A user's file setting the number at `path` (a list is given whole) to `value`."""
    name, *rest = path
    if not rest:
        return {name: value}
    if isinstance(rest[0], int):
        items = list(getattr(settings, name))
        items[rest[0]] = value
        return {name: items}
    return {name: user_mapping(getattr(settings, name), tuple(rest), value)}


def bad_cases(count: int, seed: int = 20240611) -> list:
    """`count` (command, key, user mapping) drawn from every bad kind of value (NaN,
    +-infinity, a negative number, one above 1) that a numeric key of a scenario rejects."""
    rng = np.random.default_rng(seed)
    kinds = []
    for command in SCENARIOS:
        scenario = defaults(command)
        for key, path, default in numbers(scenario):
            rejects = ["nan", *(["inf"] if key not in INF_ALLOWED else []),
                       *(["negative"] if default >= 0 and key not in SIGNED else []),
                       *(["above one"] if key in SHARES else [])]
            kinds += [(command, scenario, key, path, type(default), kind) for kind in rejects]
    cases = []
    for index in rng.choice(len(kinds), size=count, replace=False):
        command, scenario, key, path, number, kind = kinds[index]
        magnitude = float(10 ** rng.uniform(-3, 3))
        negative = -magnitude if number is float else -max(1, round(magnitude))
        value = {"nan": math.nan, "inf": float(rng.choice([-1.0, 1.0])) * math.inf,
                 "negative": negative, "above one": 1.0 + magnitude}[kind]
        cases.append(pytest.param(command, key, user_mapping(scenario, path, value),
                                  id=f"{command}-{key}-{kind}"))
    return cases


class Built(AssertionError):
    """The command got past its settings' validation to building its diagram."""


def run_with_file(monkeypatch, tmp_path, command: str, mapping: dict) -> int:
    """`drake-carry COMMAND --scenario FILE --json` (with every output it could write), its
    diagram builder raising `Built`."""
    _, module, builder = SCENARIOS[command]

    def never_built(*args, **kwargs):
        raise Built(f"{command} built its diagram")
    monkeypatch.setattr(module, builder, never_built)
    user = tmp_path / "user.yaml"
    user.write_text(yaml.safe_dump(mapping))
    outputs = [arg for flag in OUTPUTS[command] for arg in (flag, str(tmp_path / flag[2:]))]
    return main([command, "--scenario", str(user), *outputs, "--json"])


@pytest.mark.parametrize("command, key, mapping", bad_cases(N_CASES))
def test_a_bad_number_exits_2_naming_its_key_and_builds_and_writes_nothing(
        monkeypatch, tmp_path, capsys, command, key, mapping):
    assert run_with_file(monkeypatch, tmp_path, command, mapping) == 2
    out, err = capsys.readouterr()
    assert key in err and len(err.strip().splitlines()) == 1, err
    assert out == ""
    assert [p.name for p in tmp_path.iterdir()] == ["user.yaml"]


@pytest.mark.parametrize("command", SCENARIOS)
def test_a_valid_file_of_every_key_passes_to_building(monkeypatch, tmp_path, command):
    mapping = dataclasses.asdict(load_scenario(SCENARIOS[command][0], command))
    if command == "carry":  # the paper's partner: no force limits
        mapping["partner"].update(max_force_n=math.inf, max_couple_force_n=math.inf)
    with pytest.raises(Built):
        run_with_file(monkeypatch, tmp_path, command, mapping)
