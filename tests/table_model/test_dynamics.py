import numpy as np
import pytest

from drake_carry.table_model.dynamics import (
    defect_curvature_blocks,
    defect_jacobian_blocks,
    defects,
    rollout,
    state_derivative,
    state_jacobian,
)


def test_forward_acceleration_integrates_to_the_euler_sum():
    h, n = 0.1, 10
    controls = np.tile([1.0, 0.0, 0.0], (n, 1))
    states = rollout(np.zeros(6), controls, h)
    # v_k = k h; x_n = sum_k h v_k = h^2 n (n - 1) / 2
    assert states[-1, 3] == pytest.approx(n * h)
    assert states[-1, 0] == pytest.approx(h * h * n * (n - 1) / 2)
    assert states[-1, 1] == pytest.approx(0.0)


def test_a_quarter_turn_then_forward_goes_along_y():
    h = 0.01
    turn = np.zeros((200, 3))
    turn[:100, 2] = np.pi / 2          # omega ramps to pi/2 rad/s in 1 s
    turn[100:, 2] = -np.pi / 2         # and back to 0: theta gains pi/2 * 1 s
    after_turn = rollout(np.zeros(6), turn, h)[-1]
    assert after_turn[2] == pytest.approx(np.pi / 2, abs=0.02)
    assert after_turn[5] == pytest.approx(0.0, abs=1e-9)
    forward = np.zeros((100, 3))
    forward[0, 0] = 1.0 / h            # a forward speed of 1 m/s at once
    start = after_turn.copy()
    start[2] = np.pi / 2
    end = rollout(start, forward, h)[-1]
    assert end[1] - start[1] == pytest.approx(0.99, abs=1e-6)
    assert end[0] - start[0] == pytest.approx(0.0, abs=1e-9)


def test_orthogonal_velocity_moves_sideways():
    state = np.array([0.0, 0.0, 0.0, 0.0, 0.5, 0.0])
    np.testing.assert_allclose(state_derivative(state, np.zeros(3))[:2], [0.0, 0.5])


def random_problem(seed: int = 0, n: int = 5):
    rng = np.random.default_rng(seed)
    return rng.standard_normal((n + 1, 6)), rng.standard_normal((n, 3)), 0.2


def test_with_kappa_1_the_controls_are_the_world_acceleration_in_the_table_frame():
    """A table turning at 1 rad/s with no inertial control keeps its world velocity
    (the paper's model keeps its frame velocity instead, and curves)."""
    h, n = 1e-3, 1000
    start = np.array([0.0, 0.0, 0.0, 1.0, 0.0, 1.0])  # 1 m/s forward, turning
    straight = rollout(start, np.zeros((n, 3)), h, coriolis=1.0)[-1]
    assert straight[2] == pytest.approx(1.0)
    assert straight[:2] == pytest.approx([1.0, 0.0], abs=2e-3)
    # The same world velocity (1, 0) seen from the turned frame.
    assert straight[3:5] == pytest.approx([np.cos(1.0), -np.sin(1.0)], abs=2e-3)
    arc = rollout(start, np.zeros((n, 3)), h)[-1]
    assert arc[:2] == pytest.approx([np.sin(1.0), 1.0 - np.cos(1.0)], abs=2e-3)
    # kappa = 1/2: the velocity turns at half the table's rate, an arc of twice the radius.
    half = rollout(start, np.zeros((n, 3)), h, 0.5)[-1]
    assert half[:2] == pytest.approx([2 * np.sin(0.5), 2 * (1.0 - np.cos(0.5))], abs=2e-3)


def test_the_coriolis_rollout_zeroes_its_defects_and_keeps_the_speed_of_a_free_turn():
    states, controls, h = random_problem(n=8)
    for coriolis in (0.4, 1.0):
        rolled = rollout(states[0], controls, h, coriolis)
        np.testing.assert_allclose(defects(rolled, controls, h, coriolis), 0.0, atol=1e-12)
    # No control, a fast turn, long steps: the speed stays (Euler's turn would grow it).
    spin = rollout(np.array([0.0, 0.0, 0.0, 1.0, 0.0, 3.0]), np.zeros((50, 3)), 0.2,
                   coriolis=1.0)
    np.testing.assert_allclose(np.hypot(spin[:, 3], spin[:, 4]), 1.0, atol=1e-12)


def test_state_jacobian_matches_finite_differences():
    states, controls, _ = random_problem()
    numeric = np.zeros((6, 6))
    for i in range(6):
        e = np.zeros(6)
        e[i] = 1e-6
        numeric[:, i] = (state_derivative(states[0] + e, controls[0])
                         - state_derivative(states[0] - e, controls[0])) / 2e-6
    np.testing.assert_allclose(state_jacobian(states[0]), numeric, atol=1e-8)


@pytest.mark.parametrize("coriolis", [0.0, 0.6, 1.0])
def test_defect_jacobians_match_finite_differences(coriolis):
    states, controls, h = random_problem()
    d_state, d_next, d_control, d_step = defect_jacobian_blocks(states, controls, h, coriolis)
    eps = 1e-6
    for i in range(6):
        e = np.zeros_like(states)
        e[0, i] = eps
        numeric = (defects(states + e, controls, h, coriolis)
                   - defects(states - e, controls, h, coriolis))[0] / (2 * eps)
        np.testing.assert_allclose(d_state[0][:, i], numeric, atol=1e-7)
    numeric_h = (defects(states, controls, h + eps, coriolis)
                 - defects(states, controls, h - eps, coriolis)) / (2 * eps)
    np.testing.assert_allclose(d_step, numeric_h, atol=1e-7)
    np.testing.assert_allclose(d_next[0], np.eye(6))
    np.testing.assert_allclose(d_control[0][3:], -h * np.eye(3))


@pytest.mark.parametrize("coriolis", [0.0, 0.6, 1.0])
def test_defect_curvature_matches_finite_differences_of_the_jacobian(coriolis):
    states, controls, h = random_problem(n=1)
    lam = np.random.default_rng(1).standard_normal(6)

    def gradient(v: np.ndarray) -> np.ndarray:
        x = states.copy()
        x[0] = v[:6]
        d_state, _, d_control, d_step = defect_jacobian_blocks(x, v[None, 6:9], v[9], coriolis)
        return np.concatenate([lam @ d_state[0], lam @ d_control[0], [lam @ d_step[0]]])

    v = np.concatenate([states[0], controls[0], [h]])
    numeric = np.zeros((10, 10))
    for i in range(10):
        e = np.zeros(10)
        e[i] = 1e-6
        numeric[:, i] = (gradient(v + e) - gradient(v - e)) / 2e-6
    analytic = defect_curvature_blocks(states, controls, h, lam, coriolis)[0]
    np.testing.assert_allclose(analytic, numeric, atol=1e-7)
