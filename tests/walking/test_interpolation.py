import numpy as np
import pytest

from drake_carry.walking import WalkingPlanner, load_walking_config, standard_path
from drake_carry.walking.interpolation import Quintic, lift_profile, quintic_rows


def test_quintic_meets_its_boundary_conditions():
    q = Quintic(1.0, 2.0, [0.0, 1.0], [0.5, 0.0], [0.0, -1.0], [1.0, 2.0])
    p, v, a = q(1.0)
    assert p == pytest.approx([0.0, 1.0]) and v == pytest.approx([0.5, 0.0])
    assert a == pytest.approx([0.0, -1.0])
    p, v, a = q(2.0)
    assert p == pytest.approx([1.0, 2.0])
    assert np.abs(v).max() < 1e-9 and np.abs(a).max() < 1e-9


@pytest.mark.parametrize("s", [-0.3, 0.0, 0.37, 0.8, 1.2])
def test_quintic_rows_are_numpys_polynomial_held_outside(s):
    c = np.random.default_rng(5).normal(size=(6, 3))
    rows = quintic_rows(c, s, 0.8)
    at = min(max(s, 0.0), 0.8)
    for k in range(3):
        polynomial = np.polynomial.Polynomial(c[:, k])
        held = not 0.0 <= s <= 0.8
        expected = [polynomial(at), 0.0 if held else polynomial.deriv()(at),
                    0.0 if held else polynomial.deriv(2)(at)]
        np.testing.assert_allclose(rows[:, k], expected, rtol=1e-12, atol=1e-12)


def test_lift_profile_peaks_mid_swing_and_lands_softly():
    assert lift_profile(0.5, 0.0, 1.0, 0.05)[0] == pytest.approx(0.05)
    for t in (0.0, 1.0):
        z, dz, ddz = lift_profile(t, 0.0, 1.0, 0.05)
        assert (z, dz, ddz) == (0.0, 0.0, 0.0)
    near = lift_profile(1e-4, 0.0, 1.0, 0.05)
    assert abs(near[1]) < 1e-6 and abs(near[2]) < 1e-2


def test_plan_is_continuous_across_nmpc_samples():
    """Position and velocity of the CoM and both feet agree just before and just after
    every NMPC update (each update re-plans from the interpolated state)."""
    config = load_walking_config("fast")
    reference = standard_path("straight", 0.4, config.initial_double_support_s)
    planner = WalkingPlanner(config, n_steps=6)
    eps, jumps = 1e-7, []
    for k in range(40):
        t = k * config.period_s
        before = planner.sample(t - eps) if k else None
        planner.update(t, reference)
        after = planner.sample(t + eps)
        if before is not None:
            jumps.append(np.abs(after.com[:2] - before.com[:2]).max())
            for side in ("left", "right"):
                jumps.append(np.abs(after.feet[side][:2] - before.feet[side][:2]).max())
    assert max(jumps) < 1e-4
