import numpy as np
import pytest

from drake_carry.walking import WalkingPlanner, load_walking_config, standard_path
from drake_carry.walking.interpolation import Quintic, lift_profile, quintic_rows, settle_profile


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


def test_settle_profile_goes_from_the_drop_to_rest_smoothly():
    assert settle_profile(0.0, 0.8, 0.04) == (0.04, 0.0, 0.0)
    assert settle_profile(0.8, 0.8, 0.04) == settle_profile(2.0, 0.8, 0.04) == (0.0, 0.0, 0.0)
    assert settle_profile(0.4, 0.8, 0.04)[0] == pytest.approx(0.02)
    t, h = np.linspace(0.0, 0.8, 8001), 1e-4
    z = np.array([settle_profile(s, 0.8, 0.04) for s in t])
    assert np.all(np.diff(z[:, 0]) <= 0)  # it only goes down
    np.testing.assert_allclose(np.gradient(z[:, 0], h), z[:, 1], atol=1e-5)
    np.testing.assert_allclose(np.gradient(z[:, 1], h), z[:, 2], atol=1e-3)
    near_end = settle_profile(0.8 - 1e-4, 0.8, 0.04)
    assert abs(near_end[1]) < 1e-6 and abs(near_end[2]) < 1e-2


def test_a_lowered_plan_settles_its_com_over_the_initial_double_support():
    config = load_walking_config("fast")
    config.com_lowering_m = 0.05
    planner = WalkingPlanner(config, n_steps=4)
    planner.update(0.0, standard_path("straight", 0.4, config.initial_double_support_s))
    start, end = planner.sample(0.0).com, planner.sample(config.initial_double_support_s).com
    assert start[0, 2] == pytest.approx(config.com_height_m + 0.05)
    assert end[0, 2] == pytest.approx(config.com_height_m)
    assert start[1, 2] == start[2, 2] == end[1, 2] == end[2, 2] == 0.0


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
