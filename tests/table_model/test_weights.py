"""The model's scalar fields in a weights file: kappa (`coriolis`) and lambda
(`return_lateral`)."""

import dataclasses
import json

import pytest

from drake_carry.errors import BadInput
from drake_carry.table_model.weights import PAPER_WEIGHTS, load_weights
from tests.table_model.conftest import TRUE_WEIGHTS


@pytest.mark.parametrize("key, value", [("coriolis", 0.7), ("return_lateral", 0.4)])
def test_a_model_field_round_trips_through_a_weights_file(tmp_path, key, value):
    path = tmp_path / "w.json"
    weights = dataclasses.replace(TRUE_WEIGHTS, **{key: value})
    weights.save(path)
    assert json.loads(path.read_text())[key] == value
    assert load_weights(str(path)) == weights
    TRUE_WEIGHTS.save(path)  # the paper's model: no field, as files written before it
    assert key not in json.loads(path.read_text())


@pytest.mark.parametrize("key, value, message", [
    ("coriolis", "yes", "'coriolis' must be a number"),
    ("coriolis", True, "'coriolis' must be a number"),
    ("coriolis", 1.5, "from 0 to 1"), ("coriolis", -0.1, "non-negative"),
    ("return_lateral", "yes", "'return_lateral' must be a number"),
    ("return_lateral", None, "'return_lateral' must be a number"),
    ("return_lateral", 0.0, "above 0 and at most 1"),
    ("return_lateral", 1.5, "above 0 and at most 1")])
def test_a_bad_model_field_in_a_weights_file_is_refused_by_name(tmp_path, key, value, message):
    path = tmp_path / "w.json"
    path.write_text(json.dumps({**PAPER_WEIGHTS.as_dict(), key: value}))
    with pytest.raises(BadInput, match=message):
        load_weights(str(path))
