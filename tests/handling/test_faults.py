import math

import numpy as np
import pytest

from drake_carry.geometry import GRAVITY
from drake_carry.handling.faults import (
    FAULT_NAMES,
    Fault,
    FaultSizes,
    active,
    effects,
    parse_fault,
    pose_noise,
)

SIZES = FaultSizes()
MASS = 20.0


def _at(texts, tau, clock=None):
    return effects([parse_fault(t) for t in texts], tau, tau if clock is None else clock,
                   MASS, SIZES)


@pytest.mark.parametrize("name", FAULT_NAMES)
def test_every_name_parses_with_its_onset(name):
    assert parse_fault(f"{name}@2.5") == Fault(name, 2.5)
    assert parse_fault(f"{name}@2.5").text == f"{name}@2.5"


@pytest.mark.parametrize("text, names", [
    ("drop@1", "the name must be one of"), ("let-go", "give its onset"),
    ("let-go@", "give its onset"), ("let-go@-1", "give its onset"),
    ("let-go@nan", "give its onset"), ("let-go@soon", "give its onset")])
def test_a_bad_fault_is_refused_naming_it(text, names):
    with pytest.raises(ValueError, match=names) as error:
        parse_fault(text)
    assert repr(text) in str(error.value)


def test_nothing_acts_before_the_carry_or_before_the_onset():
    every = [f"{name}@3" for name in FAULT_NAMES]
    for tau in (math.nan, 0.0, 2.99):
        now = _at(every, tau, clock=1.0)
        assert now.human_holding == (1.0, 1.0) and now.human_clock_s == 1.0
        assert not (now.pose_degraded or now.predictor_failure or now.qp_failure)
        assert np.all(now.table_force_n == 0) and np.all(now.pelvis_force_n == 0)


def test_letting_go_is_for_good_and_one_hand_is_the_first():
    assert _at(["let-go@1"], 50.0).human_holding == (0.0, 0.0)
    assert _at(["let-go-one-hand@1"], 1.0).human_holding == (0.0, 1.0)


def test_stop_freezes_the_human_clock_and_reverse_plays_it_back_to_the_start():
    assert _at(["stop@2"], 5.0).human_clock_s == 2.0
    assert _at(["reverse@2"], 2.5).human_clock_s == pytest.approx(1.5)
    assert _at(["reverse@2"], 9.0).human_clock_s == 0.0
    assert _at(["reverse@2"], 2.5, clock=1.0).human_clock_s == 1.0  # never ahead of it


def test_the_pushes_act_for_their_durations_only():
    for name, size, duration in (("shove-table", SIZES.shove_force_n, SIZES.shove_s),
                                 ("push-robot", SIZES.push_force_n, SIZES.push_s)):
        port = "table_force_n" if name == "shove-table" else "pelvis_force_n"
        np.testing.assert_array_equal(getattr(_at([f"{name}@1"], 1.0), port), [0, size, 0])
        assert np.all(getattr(_at([f"{name}@1"], 1.0 + duration), port) == 0)


def test_heavier_and_lighter_add_and_take_off_a_share_of_the_weight():
    weight = SIZES.mass_change * MASS * GRAVITY
    assert _at(["heavier@0"], 7.0).table_force_n[2] == pytest.approx(-weight)
    assert _at(["lighter@0"], 7.0).table_force_n[2] == pytest.approx(weight)


def test_the_failures_last_their_stretch():
    assert active(Fault("qp-failure", 1.0), 1.0 + 0.9 * SIZES.qp_failure_s, SIZES)
    assert not active(Fault("qp-failure", 1.0), 1.0 + SIZES.qp_failure_s, SIZES)
    assert _at(["predictor-failure@1"], 1.5).predictor_failure
    assert _at(["noisy-pose@1"], 100.0).pose_degraded


def test_the_pose_noise_is_white_of_its_size_and_the_same_in_every_run():
    draws = np.array([pose_noise(k, SIZES) for k in range(4000)])
    np.testing.assert_allclose(draws.std(axis=0), [0.005, 0.005, 0.01], rtol=0.05)
    assert abs(np.corrcoef(draws[:-1, 0], draws[1:, 0])[0, 1]) < 0.05
    np.testing.assert_array_equal(pose_noise(17, SIZES), pose_noise(17, SIZES))


@pytest.mark.parametrize("field, value", [("shove_s", -1.0), ("pose_noise_m", math.nan),
                                          ("mass_change", 1.0), ("pose_rate_hz", 0.0)])
def test_bad_sizes_are_refused_naming_the_key(field, value):
    with pytest.raises(ValueError, match=f"fault_sizes.{field}"):
        FaultSizes(**{field: value}).validate()
