"""A sweep's summary: grouped by the settings that vary, averaged over the trajectories,
falls and failed runs counted."""

import pytest

from drake_carry.report.sweep import summarise_sweep, write_sweep_summary
from tests.conftest import assert_drawn_figure


def rows() -> list[dict]:
    made = []
    for side in (1, 2):
        for name, speed in (("d1_a", 0.2), ("d1_b", 0.4)):
            made.append({"key": f"{side}{name}", "run": "carry", "trajectory": name,
                         "robot_side": side, "fixed": 1.0, "fell": side == 2 and speed > 0.3,
                         "speed_mps": speed * side, "phases": "[]", "error": "",
                         "version": "0.1.0"})
    made.append({"key": "x", "run": "carry", "trajectory": "d1_c", "robot_side": 2,
                 "fixed": 1.0, "error": "RuntimeError: no", "version": "0.1.0"})
    return made


def test_runs_are_grouped_by_the_varied_settings_over_the_trajectories():
    table = summarise_sweep(rows(), ["trajectory", "robot_side", "fixed"])
    assert table.by == ["robot_side"] and table.labels == ["1", "2"]
    lines = table.markdown.splitlines()
    assert lines[0] == "| robot_side | runs | failed | falls | speed_mps (mean) |"
    assert lines[2:] == ["| 1 | 2 | 0 | 0 | 0.300 |", "| 2 | 3 | 1 | 1 | 0.600 |"]
    assert table.means["falls"] == [0.0, 1.0]
    assert table.means["speed_mps"] == pytest.approx([0.3, 0.6])


def test_the_summary_and_its_figure_are_written_beside_the_rows(tmp_path):
    out = tmp_path / "runs.csv"
    written = write_sweep_summary(rows(), ["trajectory", "robot_side"], "carry", out)
    text = (tmp_path / "runs.md").read_text()
    assert "grouped by robot_side (means over the trajectories)" in text
    assert written["figure"] == str(tmp_path / "runs.png")
    assert_drawn_figure(tmp_path / "runs.png")
