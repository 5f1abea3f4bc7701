import numpy as np
import pytest

from drake_carry.partner.human import PartnerGains, grip_goal, hand_forces, hand_goals
from drake_carry.scenarios.settings import DIAGRAMS_PACKAGE
from drake_carry.yaml_files import load_typed, resource_text

GAINS = PartnerGains()


def hand_force(position, velocity, goal, height, share, gains):
    """One hand alone."""
    return hand_forces(position, velocity, goal, height, share, gains)[0]
HEIGHT = 0.9
ZERO = np.zeros(3)
HOLDS = np.array([[-0.56, 0.38, -0.06], [-0.56, -0.38, -0.06]])


def _preset(name: str) -> PartnerGains:
    return load_typed(PartnerGains, resource_text(DIAGRAMS_PACKAGE, f"partners/{name}.yaml"),
                      name)


def test_the_grip_goal_is_the_point_on_the_target_pose():
    p_TG = np.array([-0.6, 0.1, 0.0])
    assert grip_goal(np.array([1.0, 2.0, 0.0]), p_TG) == pytest.approx([0.4, 2.1])
    assert grip_goal(np.array([1.0, 2.0, np.pi / 2]), p_TG) == pytest.approx([0.9, 1.4])


@pytest.mark.parametrize("seed", range(3))
def test_the_paper_preset_is_eq_6_at_each_hand(seed):
    """F_x = -K (x - x_S) - mu v_x, F_y likewise, F_z = -K_z (z - z_ref) - mu_z v_z, with
    K = 1, mu = 4, K_z = 300, mu_z = 50 and no weight term or limit, at both hands."""
    paper = _preset("paper")
    rng = np.random.default_rng(seed)
    positions, velocities = rng.normal(size=(2, 3)), rng.normal(size=(2, 3))
    subject = rng.normal(size=3)
    goals = hand_goals(np.zeros(3), subject, HOLDS, paper)
    forces = hand_forces(positions, velocities, goals, HEIGHT, 0.0, paper)
    expected = np.column_stack([-1.0 * (positions[:, :2] - subject[:2]) - 4.0 * velocities[:, :2],
                                -300.0 * (positions[:, 2] - HEIGHT) - 50.0 * velocities[:, 2]])
    np.testing.assert_allclose(forces, expected, rtol=1e-12)
    far = hand_forces(positions + [100.0, 0, 0], velocities, goals, HEIGHT, 0.0, paper)
    np.testing.assert_allclose(far[:, 0], expected[:, 0] - 100.0)  # no limit


def test_the_leading_hands_pull_toward_their_holds_on_the_target():
    target = np.array([2.0, 1.0, np.pi / 2])
    goals = hand_goals(target, np.zeros(3), HOLDS, GAINS)
    np.testing.assert_allclose(goals, [grip_goal(target, hold) for hold in HOLDS])
    at_rest = hand_force(np.array([*goals[0], HEIGHT]), ZERO, goals[0], HEIGHT, 50.0, GAINS)
    assert at_rest == pytest.approx([0.0, 0.0, 50.0], abs=1e-12)


def test_the_horizontal_pull_saturates_along_the_error():
    goal = np.zeros(2)
    near = hand_force(np.array([-0.1, 0.0, HEIGHT]), ZERO, goal, HEIGHT, 0.0, GAINS)
    assert near[:2] == pytest.approx([GAINS.stiffness_n_per_m * 0.1, 0.0])
    far = hand_force(np.array([-3.0, -4.0, HEIGHT]), ZERO, goal, HEIGHT, 0.0, GAINS)
    assert np.linalg.norm(far[:2]) == pytest.approx(GAINS.max_force_n)
    assert far[:2] / GAINS.max_force_n == pytest.approx([0.6, 0.8])
    assert far[2] == pytest.approx(0.0)  # the limit is horizontal only


def test_a_pull_at_its_limit_leaves_the_couple_that_turns_the_table_whole():
    # both hands 1 m behind their goals, the left one also 1 m to the right of its own:
    # the common pull (75 N forward, 37.5 N left) is cut to 20 N, the couple (37.5 N
    # left and right) to 20 N per hand, each along itself
    positions = np.array([[-1.0, 1.0, HEIGHT], [-1.0, -0.3, HEIGHT]])
    goals = np.array([[0.0, 0.0], [0.0, -0.3]])
    free = hand_forces(positions, np.zeros((2, 3)), goals, HEIGHT, 0.0,
                       PartnerGains(max_force_n=np.inf, max_couple_force_n=np.inf))
    pull, couple = free[:, :2].mean(axis=0), free[:, :2] - free[:, :2].mean(axis=0)
    assert couple[0] == pytest.approx([0.0, -37.5])
    limited = hand_forces(positions, np.zeros((2, 3)), goals, HEIGHT, 0.0, GAINS)
    expected = (pull * GAINS.max_force_n / np.linalg.norm(pull)
                + couple * GAINS.max_couple_force_n / 37.5)
    np.testing.assert_allclose(limited[:, :2], expected, rtol=1e-12)
    # the couple's torque about the hands' middle is the limited couple's, whatever the pull
    middle = positions[:, :2].mean(axis=0)
    arms = positions[:, :2] - middle
    torque = np.sum(arms[:, 0] * limited[:, 1] - arms[:, 1] * limited[:, 0])
    assert torque == pytest.approx(np.sum(arms[:, 0] * couple[:, 1] - arms[:, 1] * couple[:, 0])
                                   * GAINS.max_couple_force_n / 37.5)


def test_the_vertical_force_is_the_weight_share_plus_a_height_spring_damper():
    force = hand_force(np.array([0.0, 0.0, HEIGHT - 0.02]), np.array([0.0, 0.0, -0.1]),
                       np.zeros(2), HEIGHT, 50.0, GAINS)
    assert force[2] == pytest.approx(50.0 + GAINS.height_stiffness_n_per_m * 0.02
                                     + GAINS.height_damping_n_s_per_m * 0.1)


def test_the_shipped_presets_load_and_the_leading_one_is_the_default():
    assert _preset("leading") == PartnerGains()
    assert _preset("paper").max_force_n == np.inf


@pytest.mark.parametrize("field, value", [
    ("pull_toward", "nowhere"), ("stiffness_n_per_m", -1.0), ("damping_n_s_per_m", np.nan),
    ("max_force_n", -5.0), ("max_couple_force_n", np.nan), ("load_share", 1.5)])
def test_bad_gains_are_named(field, value):
    with pytest.raises(ValueError, match=f"partner.{field}"):
        PartnerGains(**{field: value}).validate()
