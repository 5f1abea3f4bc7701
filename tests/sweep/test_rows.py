"""Sweep rows: stable keys, flattened reports, one complete line per row, resumable."""

import pytest

from drake_carry.errors import BadInput
from drake_carry.sweep.rows import RowFile, RunSpec, flatten, parse_cell


def test_a_spec_key_depends_on_the_name_and_the_settings_only():
    a = RunSpec("carry", {"robot_side": 1, "partner.max_force_n": 30.0})
    b = RunSpec("carry", {"partner.max_force_n": 30.0, "robot_side": 1})
    assert a.key == b.key and len(a.key) == 16
    assert a.key != RunSpec("follow", dict(a.overrides)).key
    assert a.key != RunSpec("carry", {"robot_side": 2, "partner.max_force_n": 30.0}).key


def test_flatten_names_nested_values_with_dots():
    assert flatten({"a": 1, "b": {"c": 2, "d": {"e": [1, 2]}}}) == {"a": 1, "b.c": 2,
                                                                 "b.d.e": [1, 2]}


def test_rows_read_back_bit_identical(tmp_path):
    path = tmp_path / "runs.csv"
    file = RowFile(path)
    row = {"key": "k1", "x": 0.1 + 0.2, "n": 3, "ok": True, "goal": [1.5, 0.0, 0.0],
           "none": None, "text": "two\nlines", "error": ""}
    file.append(row)
    file.close()
    back = RowFile(path).by_key()["k1"]
    assert back["x"] == 0.1 + 0.2 and back["n"] == 3 and back["ok"] is True
    assert back["goal"] == "[1.5, 0.0, 0.0]" and back["none"] is None
    assert back["text"] == "two lines"  # one physical line per row
    assert parse_cell("inf") == float("inf")


def test_a_new_column_rewrites_the_header_and_keeps_the_rows(tmp_path):
    path = tmp_path / "runs.csv"
    file = RowFile(path)
    file.append({"key": "k1", "error": "RuntimeError: no"})
    file.append({"key": "k2", "d_xy": 0.5, "error": ""})
    file.close()
    lines = path.read_text().splitlines()
    assert lines[0] == "key,error,d_xy" and lines[1] == "k1,RuntimeError: no,"
    assert RowFile(path).by_key()["k2"]["d_xy"] == 0.5


def test_a_line_cut_by_an_interruption_is_dropped_and_the_file_continues(tmp_path):
    path = tmp_path / "runs.csv"
    file = RowFile(path)
    for key in ("k1", "k2"):
        file.append({"key": key, "v": 1.0, "error": ""})
    file.close()
    path.write_text(path.read_text() + "k3,1.")  # killed inside the third write
    file = RowFile(path)
    assert set(file.by_key()) == {"k1", "k2"}
    file.append({"key": "k3", "v": 2.0, "error": ""})
    file.close()
    assert path.read_text().splitlines()[-1] == "k3,2.0,"
    assert set(RowFile(path).by_key()) == {"k1", "k2", "k3"}


@pytest.mark.parametrize("text", ["fold,evaluation\n1,2\n", "key,error\nk1\n"])
def test_a_file_that_is_not_a_sweep_is_refused(tmp_path, text):
    path = tmp_path / "other.csv"
    path.write_text(text)
    with pytest.raises(BadInput, match="other.csv"):
        RowFile(path)
