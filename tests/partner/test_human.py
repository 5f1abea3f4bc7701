import numpy as np
import pytest

from drake_carry.partner.human import PartnerGains, grip_force, grip_goal, yaw_torque

GAINS = PartnerGains()
P_TG = np.array([-0.6, 0.1, 0.0])  # grip in the table frame
HEIGHT, WEIGHT = 0.78, 100.0
ZERO = np.zeros(3)


def _at_goal(target) -> np.ndarray:
    return np.array([*grip_goal(np.asarray(target, float), P_TG), HEIGHT])


def test_the_grip_goal_is_the_grip_on_the_target_pose():
    assert grip_goal(np.array([1.0, 2.0, 0.0]), P_TG) == pytest.approx([0.4, 2.1])
    assert grip_goal(np.array([1.0, 2.0, np.pi / 2]), P_TG) == pytest.approx([0.9, 1.4])


def test_no_horizontal_force_at_rest_on_the_target():
    target = np.array([1.0, -0.5, 0.7])
    force = grip_force(_at_goal(target), ZERO, target, P_TG, HEIGHT, WEIGHT, GAINS)
    assert force == pytest.approx([0.0, 0.0, GAINS.load_share * WEIGHT], abs=1e-12)


def test_the_pull_is_a_spring_toward_the_goal_saturated_at_max_force():
    target = np.array([0.0, 0.0, 0.0])
    near = _at_goal(target) - [0.1, 0.0, 0.0]  # 0.1 m short of the goal along x
    force = grip_force(near, ZERO, target, P_TG, HEIGHT, WEIGHT, GAINS)
    assert force[:2] == pytest.approx([GAINS.stiffness_n_per_m * 0.1, 0.0])
    far = _at_goal(target) - [3.0, 4.0, 0.0]
    force = grip_force(far, ZERO, target, P_TG, HEIGHT, WEIGHT, GAINS)
    assert np.linalg.norm(force[:2]) == pytest.approx(GAINS.max_force_n)
    assert force[:2] / GAINS.max_force_n == pytest.approx([0.6, 0.8])  # along the error
    assert force[2] == pytest.approx(GAINS.load_share * WEIGHT)  # the limit is horizontal only


def test_damping_opposes_the_grip_velocity():
    target = np.array([0.0, 0.0, 0.0])
    velocity = np.array([0.1, -0.2, -0.05])
    force = grip_force(_at_goal(target), velocity, target, P_TG, HEIGHT, WEIGHT, GAINS)
    assert force[:2] == pytest.approx(-GAINS.damping_n_s_per_m * velocity[:2])
    assert force[2] == pytest.approx(GAINS.load_share * WEIGHT
                                     + GAINS.height_damping_n_s_per_m * 0.05)


def test_the_vertical_force_is_the_load_share_plus_a_height_spring():
    target = np.array([0.0, 0.0, 0.0])
    low = _at_goal(target) - [0.0, 0.0, 0.02]
    gains = PartnerGains(load_share=0.3)
    force = grip_force(low, ZERO, target, P_TG, HEIGHT, WEIGHT, gains)
    assert force[2] == pytest.approx(0.3 * WEIGHT + gains.height_stiffness_n_per_m * 0.02)


def test_the_yaw_torque_turns_toward_the_target_heading():
    assert yaw_torque(0.0, 0.0, 0.1, GAINS) == pytest.approx(GAINS.yaw_stiffness_n_m_per_rad * 0.1)
    assert yaw_torque(0.1, 0.0, 0.0, GAINS) == pytest.approx(-GAINS.yaw_stiffness_n_m_per_rad * 0.1)
    assert yaw_torque(0.0, 0.2, 0.0, GAINS) == pytest.approx(-GAINS.yaw_damping_n_m_s_per_rad * 0.2)


def test_the_yaw_error_wraps_the_short_way_round():
    # from 3.1 rad to -3.1 rad is +0.083 rad through pi, not -6.2 rad back
    torque = yaw_torque(3.1, 0.0, -3.1, GAINS)
    assert torque == pytest.approx(GAINS.yaw_stiffness_n_m_per_rad * (2 * np.pi - 6.2))


def test_the_yaw_torque_saturates():
    assert yaw_torque(0.0, 0.0, 2.0, GAINS) == GAINS.max_torque_n_m
    assert yaw_torque(0.0, 0.0, -2.0, GAINS) == -GAINS.max_torque_n_m
    assert yaw_torque(0.0, 10.0, 0.0, GAINS) == -GAINS.max_torque_n_m
    assert isinstance(yaw_torque(0.0, 0.0, 0.1, GAINS), float)


def test_the_gains_load_from_yaml():
    from pydrake.common.yaml import yaml_load_typed

    gains = yaml_load_typed(schema=PartnerGains, data="max_force_n: 25.0\nload_share: 0.4\n")
    assert gains == PartnerGains(max_force_n=25.0, load_share=0.4)
