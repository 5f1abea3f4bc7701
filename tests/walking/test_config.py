import dataclasses

import pytest

from drake_carry.errors import BadInput
from drake_carry.walking import load_walking_config
from drake_carry.walking.config import named_configs


def test_shipped_configurations():
    assert set(named_configs()) >= {"paper", "fast"}
    paper, fast = load_walking_config("paper"), load_walking_config("fast")
    assert (paper.period_s, paper.horizon, paper.step_duration_s, paper.double_support_s) == \
        (0.3, 16, 2.4, 0.3)
    assert (fast.period_s, fast.horizon, fast.step_duration_s) == (0.1, 16, 0.8)


@pytest.mark.parametrize("low, gait", [("carry_low", "carry"), ("stride_low", "stride")])
def test_the_low_gaits_are_their_gaits_with_the_com_lowered(low, gait):
    lowered, plain = load_walking_config(low), load_walking_config(gait)
    assert lowered.com_lowering_m > 0 and plain.com_lowering_m == 0
    assert dataclasses.replace(lowered, com_lowering_m=0.0) == plain


def test_yaml_file_overrides_defaults(tmp_path):
    path = tmp_path / "walk.yaml"
    path.write_text("period_s: 0.2\nstep_duration_s: 1.2\ncom_height_m: 0.9\n")
    config = load_walking_config(str(path))
    assert (config.period_s, config.com_height_m, config.horizon) == (0.2, 0.9, 16)


@pytest.mark.parametrize("text", ["period_s: -0.1\n", "double_support_s: 5.0\n",
                                  "first_swing: middle\n", "no_such_field: 1\n",
                                  "com_lowering_m: -0.01\n", "com_lowering_m: 0.9\n",
                                  "reach_diagonal_m: 0.0\n", "reach_diagonal_m: .nan\n"])
def test_bad_yaml_configs_are_bad_input(tmp_path, text):
    path = tmp_path / "walk.yaml"
    path.write_text(text)
    with pytest.raises(BadInput):
        load_walking_config(str(path))


def test_the_carry_gaits_cut_their_reach_boxs_corners(tmp_path):
    assert load_walking_config("carry").reach_diagonal_m == 0.40
    assert load_walking_config("stride").reach_diagonal_m == 0.40
    assert load_walking_config("fast").reach_diagonal_m == float("inf")  # the plain box
    path = tmp_path / "walk.yaml"
    path.write_text("reach_diagonal_m: .inf\n")
    assert load_walking_config(str(path)).reach_diagonal_m == float("inf")


def test_unknown_config_name_is_bad_input():
    with pytest.raises(BadInput):
        load_walking_config("slow")
