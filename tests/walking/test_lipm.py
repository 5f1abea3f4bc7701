import numpy as np
import pytest

from drake_carry.geometry import GRAVITY
from drake_carry.walking.lipm import Preview, integrate_jerks, step


def step_one(x: np.ndarray, jerk: float, tau: float) -> np.ndarray:
    """`step` of one state (3,) under one jerk."""
    return step(np.reshape(x, (3, 1)), np.array([jerk]), tau)[:, 0]


def test_preview_rows_match_step_by_step_integration():
    period, horizon, height = 0.1, 16, 0.87
    preview = Preview(period, horizon, height)
    rng = np.random.default_rng(0)
    x0, jerks = rng.normal(size=3), rng.normal(size=horizon)
    x = x0.copy()
    for k in range(horizon):
        for tau in (0.03, period):
            p, v, a = step_one(x, jerks[k], tau)
            for quantity, expected in (("pos", p), ("vel", v), ("acc", a),
                                       ("zmp", p - height / GRAVITY * a)):
                row_x, row_u = preview.rows(k, tau, quantity)
                assert row_x @ x0 + row_u @ jerks == pytest.approx(expected, abs=1e-12)
        x = step_one(x, jerks[k], period)


def test_constant_jerk_is_a_cubic():
    x = np.array([0.1, 0.2, 0.3])
    p, v, a = step_one(x, 2.0, 0.5)
    assert p == pytest.approx(0.1 + 0.2 * 0.5 + 0.3 * 0.125 + 2.0 * 0.125 / 6)
    assert v == pytest.approx(0.2 + 0.3 * 0.5 + 2.0 * 0.125)
    assert a == pytest.approx(0.3 + 1.0)


@pytest.mark.parametrize("t", [1.0, 1.04, 1.1, 1.27, 1.5])
def test_integrated_jerks_are_the_piecewise_cubic(t):
    """From t0 = 1 s, jerks held 0.1 s each (zero after the third): the CoM's
    position, velocity and acceleration are the piecewise cubic's, piece by piece."""
    rng = np.random.default_rng(2)
    x0, jerks = rng.normal(size=(3, 2)), rng.normal(size=(3, 2))
    expected, t0 = x0.copy(), 1.0
    for k in range(4):
        tau = min(max(t - t0, 0.0), 0.1) if k < 3 else max(t - t0, 0.0)
        u = jerks[k] if k < 3 else np.zeros(2)
        c, c_dot, c_ddot = expected
        expected = np.array([c + tau * c_dot + tau**2 / 2 * c_ddot + tau**3 / 6 * u,
                             c_dot + tau * c_ddot + tau**2 / 2 * u, c_ddot + tau * u])
        t0 += 0.1
    np.testing.assert_allclose(integrate_jerks(x0, 1.0, jerks, 0.1, t), expected, rtol=1e-12,
                               atol=1e-12)
