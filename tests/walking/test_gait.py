import pytest

from drake_carry.walking.config import WalkingConfig
from drake_carry.walking.gait import Gait

CONFIG = WalkingConfig(period_s=0.1, step_duration_s=0.8, double_support_s=0.2,
                       initial_double_support_s=0.8, first_swing="right")


def test_phases_of_the_state_machine():
    gait = Gait(CONFIG, n_steps=3)
    start = gait.phase(0.0)
    assert (start.from_step, start.to_step, start.blend, start.swing_step) == (-2, -1, 0.5, None)
    single = gait.phase(1.0)  # step 0 swings from 0.8 to 1.4 on support -1
    assert (single.from_step, single.to_step, single.swing_step) == (-1, -1, 0)
    double = gait.phase(1.5)
    assert (double.from_step, double.to_step, double.swing_step) == (-1, 0, None)
    assert double.blend == pytest.approx(0.5)
    last = gait.phase(gait.touchdown(2) + CONFIG.double_support_s / 2)
    assert last.blend == pytest.approx(0.25)  # the last transfer stops half-way
    standing = gait.phase(100.0)
    assert (standing.from_step, standing.to_step, standing.blend) == (1, 2, 0.5)


def test_sides_alternate_from_the_first_swing():
    gait = Gait(CONFIG)
    assert [gait.side(i) for i in (-2, -1, 0, 1, 2)] == ["right", "left", "right", "left", "right"]
    assert gait.touchdown(1) == pytest.approx(0.8 + 0.8 + 0.6)
    assert gait.exists(10**6)


@pytest.mark.parametrize("n_steps", [None, 3])
def test_swing_step_and_step_index_agree_with_the_phases(n_steps):
    gait = Gait(CONFIG, n_steps=n_steps)
    for k in range(6000):  # 1 ms ticks over 6 s, the cycles' edges included
        t = k * 1e-3
        assert gait.swing_step(t) == gait.phase(t).swing_step
        i = gait.step_index(t)  # the cycle from liftoff(i) to liftoff(i + 1)
        if i < 0:
            assert t < gait.liftoff(0) + 1e-9
        else:
            assert gait.liftoff(i) - 1e-9 <= t < gait.liftoff(i + 1) + 1e-9
