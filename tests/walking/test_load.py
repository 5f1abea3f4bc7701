import numpy as np
import pytest

from drake_carry.geometry import GRAVITY
from drake_carry.walking.load import zmp_shift

MASS = 95.0


def test_a_weight_held_ahead_moves_the_zmp_forward_by_its_share_of_the_moment():
    load = 100.0  # N, 0.4 m ahead of the CoM: (m g + L) d = L 0.4
    shift = zmp_shift([[0, 0, 0, 0, 0, -load]], [[0.4, 0.0, 0.9]], np.zeros(2), MASS)
    assert shift == pytest.approx([load * 0.4 / (MASS * GRAVITY + load), 0.0])


def test_a_pull_at_hand_height_moves_the_zmp_toward_it_and_a_torque_counts_too():
    shift = zmp_shift([[0, 0, 0, 0, 40.0, 0]], [[1.0, 2.0, 0.9]], np.array([1.0, 2.0]), MASS)
    assert shift == pytest.approx([0.0, 40.0 * 0.9 / (MASS * GRAVITY)])
    # A pitch torque tau_y on the robot is what a forward force at height does.
    torque = zmp_shift([[0, 36.0, 0, 0, 0, 0]], [[0, 0, 0]], np.zeros(2), MASS)
    assert torque == pytest.approx([36.0 / (MASS * GRAVITY), 0.0])


def test_two_hands_add_and_a_load_the_feet_cannot_carry_is_refused():
    wrenches = [[0, 0, 0, 0, 0, -50.0]] * 2
    both = zmp_shift(wrenches, [[0.4, 0.2, 0.9], [0.4, -0.2, 0.9]], np.zeros(2), MASS)
    assert both == pytest.approx([100.0 * 0.4 / (MASS * GRAVITY + 100.0), 0.0])
    with pytest.raises(ValueError, match="off its feet"):
        zmp_shift([[0, 0, 0, 0, 0, MASS * GRAVITY + 1]], [[0, 0, 1]], np.zeros(2), MASS)
