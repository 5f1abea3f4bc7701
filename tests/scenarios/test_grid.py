"""Sweep grids: the cartesian product of the axes, `trajectory: [all]`, bad grids refused
naming the key."""

import pytest

from drake_carry.errors import BadInput
from drake_carry.scenarios.grid import load_grid
from drake_carry.study.data import Dataset


def grid_file(tmp_path, text: str):
    path = tmp_path / "grid.yaml"
    path.write_text(text)
    return path


def test_the_runs_are_the_product_of_the_axes_first_axis_slowest(tmp_path):
    grid = load_grid(grid_file(tmp_path, "scenario: carry\ngrid:\n  robot_side: [1, 2]\n"
                                         "  partner.max_force_n: [30.0, 40.0, 60.0]\n"),
                     Dataset())
    assert grid.scenario == "carry" and list(grid.axes) == ["robot_side", "partner.max_force_n"]
    assert len(grid.runs) == 6
    assert grid.runs[:4] == [{"robot_side": 1, "partner.max_force_n": 30.0},
                             {"robot_side": 1, "partner.max_force_n": 40.0},
                             {"robot_side": 1, "partner.max_force_n": 60.0},
                             {"robot_side": 2, "partner.max_force_n": 30.0}]


def test_trajectory_all_is_every_trajectory_of_the_data(tmp_path):
    data = Dataset()
    grid = load_grid(grid_file(tmp_path, "scenario: follow\ngrid:\n  trajectory: [all]\n"
                                         "  robot_side: [2]\n"), data)
    assert [run["trajectory"] for run in grid.runs] == data.names()
    assert len(grid.runs) == 14


def test_the_example_grid_loads():
    from pathlib import Path

    grid = load_grid(Path(__file__).resolve().parents[2] / "diagrams" / "sweeps" /
                     "stand_push.yaml", Dataset())
    assert grid.scenario == "stand" and len(grid.runs) == 6


@pytest.mark.parametrize("text, message", [
    ("scenario: carry\ngrid:\n  partner.max_force: [30]\n", "unknown key 'partner.max_force'"),
    ("scenario: carry\ngrid:\n  robot_side: []\n", "axis 'robot_side' must be a non-empty"),
    ("scenario: carry\ngrid:\n  robot_side: 1\n", "axis 'robot_side' must be a non-empty"),
    ("scenario: lift\ngrid:\n  robot_side: [1]\n", "unknown scenario 'lift'"),
    ("scenario: carry\ngrid:\n  partner.max_force_n: [strong]\n",
     "'partner.max_force_n' has the wrong type"),
    ("scenario: carry\ngrid:\n  trajectory: [d9_p9_nowhere_1]\n", "'d9_p9_nowhere_1'"),
    ("scenario: carry\ngrid:\n  robot_side: [3]\n", "robot_side"),
    ("scenario: carry\ngrids:\n  robot_side: [1]\n", "unknown key 'grids'"),
    ("scenario: carry\ngrid: {}\n", "at least one setting"),
])
def test_a_bad_grid_names_the_key(tmp_path, text, message):
    with pytest.raises(BadInput, match=message):
        load_grid(grid_file(tmp_path, text), Dataset())
