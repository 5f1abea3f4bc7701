import numpy as np
import pytest

from drake_carry.scenarios.carry_metrics import carried_speed


def test_the_table_speed_counts_the_carry_phase_only():
    t = np.arange(0.0, 3.0, 0.01)
    carrying = (t >= 0.5) & (t < 2.0)
    x = np.clip(t - 0.5, 0.0, None)  # 1 m/s from 0.5 s on, through the settle after 2 s
    speed = carried_speed(np.stack([x, np.zeros_like(x)]), carrying, 0.01)
    assert speed == pytest.approx(1.0, abs=0.01)
    assert carried_speed(np.zeros((2, 5)), np.zeros(5, dtype=bool), 0.01) == 0.0
